// ShellQuoted against real shells: each word, quoted, is read back by sh and
// bash as that one word, runs nothing, and plain words stay readable.
#include "eva/common/shell_quote.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace eva {
namespace {

const std::vector<std::string> kWords = {"plain",
                                         "runs/out dir",
                                         "a b'c $(touch SENTINEL)",
                                         "`touch SENTINEL`",
                                         "\"double\"",
                                         "back\\slash",
                                         "semi;colon && touch SENTINEL",
                                         "ü é 日本",
                                         "new\nline",
                                         "*?[glob]",
                                         "'",
                                         "''",
                                         "",
                                         "-n",
                                         "tab\there",
                                         "$HOME ${PATH}",
                                         "~user",
                                         "#comment",
                                         "a%b=c:d,e@f+g",
                                         "!bang"};

// What `shell` reads `command` as: its words, one per line.
std::string WordsOf(const std::string& shell, const std::string& command, const std::string& dir) {
  const std::string script = dir + "/words.sh";
  std::ofstream(script) << "for w in " << command << "; do printf '%s\\n' \"$w\"; done\n";
  return test::RunCommand(dir, shell + " '" + script + "'").out;
}

TEST(ShellQuoteTest, EveryWordIsReadBackWholeByShAndBash) {
  const std::string dir = test::ScratchDir("shell_quote");
  for (const char* shell : {"/bin/sh", "/bin/bash"}) {
    for (const std::string& word : kWords) {
      EXPECT_EQ(WordsOf(shell, ShellQuoted(word), dir), word + "\n") << shell << ": " << word;
    }
    std::string expected;
    for (const std::string& word : kWords) expected += word + "\n";
    EXPECT_EQ(WordsOf(shell, ShellCommand(kWords), dir), expected) << shell;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/SENTINEL"));
}

TEST(ShellQuoteTest, PlainWordsStayAsTheyAre) {
  EXPECT_EQ(ShellQuoted("squeue"), "squeue");
  EXPECT_EQ(ShellQuoted("--dependency=afterok:12,13"), "--dependency=afterok:12,13");
  EXPECT_EQ(ShellQuoted("/scratch/bench/slurm/array.sbatch"), "/scratch/bench/slurm/array.sbatch");
  EXPECT_EQ(ShellQuoted("a b"), "'a b'");
  EXPECT_EQ(ShellQuoted("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuoted(""), "''");
  EXPECT_EQ(ShellCommand({"sbatch", "--array=2", "out dir/a.sbatch"}),
            "sbatch --array=2 'out dir/a.sbatch'");
}

}  // namespace
}  // namespace eva
