#include <fstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log/log_formats.h"

namespace eva::internal {

void ForEachTextRow(
    const std::string& path,
    const std::function<void(int64_t, const std::string&, const std::vector<std::string>&)>& row) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the log file");
  std::string line;
  for (int64_t number = 1; std::getline(in, line); ++number) {
    if (number == 1) StripByteOrderMark(&line);
    const std::vector<std::string> fields = SplitFields(line);
    if (!fields.empty()) row(number, line, fields);
  }
  if (in.bad()) throw Error(path + ": read error");
}

void StripByteOrderMark(std::string* first_line) {
  if (first_line->rfind("\xEF\xBB\xBF", 0) == 0) first_line->erase(0, 3);
}

bool ParseRowNumbers(const std::vector<std::string>& fields, size_t first, size_t count,
                     int64_t line, RowValidator* validator, double* out) {
  for (size_t k = 0; k < count; ++k) {
    if (!ParseFiniteNumber(fields[first + k], &out[k])) {
      validator->Reject(line, "field " + std::to_string(first + k + 1) + " '" + fields[first + k] +
                                  "' is not a finite number");
      return false;
    }
  }
  return true;
}

}  // namespace eva::internal
