// The whole contents of a file ("" when it cannot be read), for comparing
// what an output folder already holds with what a job would write.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace eva {

inline std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace eva
