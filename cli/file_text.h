// The whole contents of a file ("" when it cannot be read), for the CLI's
// comparisons of what a folder already holds.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace eva::cli {

inline std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace eva::cli
