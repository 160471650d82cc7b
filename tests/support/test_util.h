// Helpers shared by all tests, of no layer of eva: paths to shipped data
// and scratch folders, and running commands (the real `eva` binary among
// them) with their output captured.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace eva::test {

inline std::string SourcePath(const std::string& relative) {
  return std::string(EVA_SOURCE_DIR) + "/" + relative;
}

// A fresh, empty folder for one test. Named after the process too: ctest
// runs each test of a file as its own process, in parallel, and two tests
// of one file that ask for the same name must not empty each other's.
inline std::string ScratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("eva_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

// The message of the exception `run` throws ("" when it throws none).
template <typename Run>
std::string ErrorOf(Run&& run) {
  try {
    run();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// `word` in single quotes for the shell, each ' as '\'' (the tests' own,
// so that they do not trust eva's ShellQuoted).
inline std::string SingleQuoted(const std::string& word) {
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs the shell command `command` in `dir`, capturing its output.
inline CommandResult RunCommand(const std::string& dir, const std::string& command) {
  const std::string out = dir + "/.stdout", err = dir + "/.stderr";
  const std::string line = "cd " + SingleQuoted(dir) + " && " + command + " > " +
                           SingleQuoted(out) + " 2> " + SingleQuoted(err);
  const int status = std::system(line.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

// Runs `eva ARGS` in `dir` (shell syntax allowed in args).
inline CommandResult RunEva(const std::string& dir, const std::string& args) {
  return RunCommand(dir, SingleQuoted(EVA_BINARY) + " " + args);
}

}  // namespace eva::test
