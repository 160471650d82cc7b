#include "csv_dialect.h"

#include <algorithm>

#include "eva/common/text_fields.h"

namespace eva::internal {
namespace {

std::string Trimmed(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

CsvDialect CsvDialect::OfHeader(const std::string& header_line) {
  CsvDialect dialect;
  bool quoted = false;
  for (const char c : header_line) {
    if (c == '"') quoted = !quoted;
    if (!quoted && c == '#') break;
    if (quoted || (c != ',' && c != ';' && c != '\t')) continue;
    dialect.delimiter = c;
    dialect.decimal_comma = c == ';';
    return dialect;
  }
  return dialect;
}

std::vector<std::string> CsvDialect::Split(const std::string& line) const {
  if (delimiter == ' ') return SplitFields(line);
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, was_quoted = false, comment = false;
  const auto end_field = [&] {
    std::string f = was_quoted ? field : Trimmed(field);
    if (decimal_comma) std::replace(f.begin(), f.end(), ',', '.');
    fields.push_back(std::move(f));
    field.clear();
    was_quoted = false;
  };
  for (size_t i = 0; i < line.size() && !comment; ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        field += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"' && Trimmed(field).empty()) {
      quoted = was_quoted = true;
      field.clear();
    } else if (c == '#') {
      comment = true;
    } else if (c == delimiter) {
      end_field();
    } else if (!was_quoted) {  // Text after a closing quote is dropped.
      field += c;
    }
  }
  end_field();
  while (!fields.empty() && fields.back().empty()) fields.pop_back();
  return fields;
}

CsvColumn ParseCsvColumn(const std::string& field) {
  const std::string text = Trimmed(field);
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    const size_t at = text.find(open);
    if (at == std::string::npos || text.back() != close || at == 0) continue;
    return {Trimmed(text.substr(0, at)), Trimmed(text.substr(at + 1, text.size() - at - 2))};
  }
  return {text, ""};
}

std::vector<std::string> SplitCommaFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace eva::internal
