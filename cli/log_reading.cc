#include "log_reading.h"

#include <iostream>
#include <sstream>

namespace eva::cli {

std::string FormatNames() {
  std::string names;
  for (const std::string& n : LogFormatNames()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

LogRead ReadLogPrinting(const std::string& path, const TrajectoryReadOptions& options) {
  LogRead read = ReadLog(path, options);
  for (const std::string& w : read.warnings) std::cerr << "eva: warning: " << w << "\n";
  return read;
}

void PrintLines(const std::string& prefix, const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) std::cerr << prefix << line << "\n";
}

}  // namespace eva::cli
