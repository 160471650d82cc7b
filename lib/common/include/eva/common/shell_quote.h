// Quoting for a POSIX shell (sh, bash, dash): every command eva prints for a
// user to paste, or writes into a script, quotes its words with these, so
// that a folder named "a b'c $(touch x)" is one word that runs nothing.
#pragma once

#include <string>
#include <vector>

namespace eva {

// `word` as one shell word: as it is when it holds only characters no
// shell treats specially (letters, digits and _ @ % + = : , . / -), else in
// single quotes, each ' written as '\''. Any byte but NUL survives
// (newlines and non-ASCII included).
std::string ShellQuoted(const std::string& word);

// The words quoted and joined by spaces.
std::string ShellCommand(const std::vector<std::string>& words);

}  // namespace eva
