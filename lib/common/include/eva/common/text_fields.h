// Splitting and parsing the rows of the text files eva reads (CSV, TUM,
// EuRoC, point lists): fields separated by commas, semicolons, tabs or
// spaces; '#' starts a comment; a trailing '\r' (Windows line ends) is
// ignored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace eva {

// The fields of one line, comments and separators removed (empty for a blank
// or comment-only line).
std::vector<std::string> SplitFields(std::string line);

// True when the whole of `text` is a finite number (no trailing characters,
// no NaN or infinity).
bool ParseFiniteNumber(const std::string& text, double* value);

// True when the whole of `text` is a decimal integer that fits in int64.
bool ParseInteger(const std::string& text, int64_t* value);

// `text` with its ASCII letters in lower case: for names and extensions
// matched in any case.
std::string LowerCase(std::string text);

}  // namespace eva
