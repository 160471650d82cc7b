#include <zlib.h>

#include <cstring>
#include <memory>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"

namespace eva::internal {

void ForEachTextLine(const std::string& path,
                     const std::function<bool(int64_t, std::string*)>& line_fn) {
  // zlib reads gzip data and, transparently, plain files.
  const std::unique_ptr<gzFile_s, decltype(&gzclose)> file(gzopen(path.c_str(), "rb"), gzclose);
  if (file == nullptr) throw Error(path + ": cannot open the log file");
  std::vector<char> buffer(1 << 16);
  std::string line;
  int64_t number = 1;
  bool more = true;
  for (int got; more && (got = gzread(file.get(), buffer.data(),
                                      static_cast<unsigned>(buffer.size()))) > 0;) {
    for (const char *at = buffer.data(), *end = at + got; more && at < end;) {
      const char* newline = static_cast<const char*>(std::memchr(at, '\n', end - at));
      line.append(at, newline != nullptr ? newline : end);
      if (newline == nullptr) break;
      at = newline + 1;
      more = line_fn(number++, &line);
      line.clear();
    }
  }
  int error = Z_OK;
  const char* why = gzerror(file.get(), &error);
  if (error == Z_BUF_ERROR) throw Error(path + ": cut short (its gzip data end early)");
  if (error != Z_OK && error != Z_STREAM_END) {
    throw Error(path + ": a read error (" + std::string(why) + ")");
  }
  if (more && !line.empty()) line_fn(number, &line);  // The last line, without a newline.
}

void ForEachTextRow(const std::string& path,
                    const std::function<void(int64_t, const std::vector<std::string>&)>& row) {
  ForEachTextLine(path, [&](int64_t number, std::string* line) {
    if (number == 1) StripByteOrderMark(line);
    const std::vector<std::string> fields = SplitFields(*line);
    if (!fields.empty()) row(number, fields);
    return true;
  });
}

void StripByteOrderMark(std::string* first_line) {
  if (first_line->rfind("\xEF\xBB\xBF", 0) == 0) first_line->erase(0, 3);
}

bool FirstLineStartsWith(const std::string& path, const std::string& prefix) {
  bool starts = false;
  try {
    ForEachTextLine(path, [&](int64_t, std::string* line) {
      StripByteOrderMark(line);
      starts = line->rfind(prefix, 0) == 0;
      return false;
    });
  } catch (const Error&) {
    return false;  // The reader of the format chosen says what is wrong.
  }
  return starts;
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
