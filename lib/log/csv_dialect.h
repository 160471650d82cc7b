// How a CSV file writes its fields, internal to the log layer (eva's CSV
// reader): read off its header line, since the tools logs are exported with
// differ.
// - The delimiter: the first of ',', ';' and tab in the header outside
//   quotes; with none, runs of whitespace (and any of the three) separate
//   fields, as in TUM files.
// - With ';', a comma in a field, quoted or not, is its decimal separator
//   ("0,25"): the export of spreadsheets in locales that write decimals so
//   (LibreOffice, Excel in most of Europe; pandas' to_csv(sep=";",
//   decimal=","), which quotes them with QUOTE_ALL).
// - Fields may be double-quoted ("t"; a quote inside doubled), as R's
//   write.csv and Python's csv module with QUOTE_NONNUMERIC write them;
//   unquoted fields are trimmed of spaces; '#' outside quotes starts a
//   comment; a trailing '\r' is dropped; empty fields at the end of a line
//   (a delimiter ending it) are dropped.
#pragma once

#include <string>
#include <vector>

namespace eva::internal {

struct CsvDialect {
  char delimiter = ' ';  // ' ': whitespace.
  bool decimal_comma = false;

  static CsvDialect OfHeader(const std::string& header_line);
  // The fields of a line (empty for a blank or comment-only one).
  std::vector<std::string> Split(const std::string& line) const;
};

// The fields of a line of plain comma-separated values, as tools that write
// them without a dialect do (Motive, rostopic): split at every comma outside
// double quotes (the quotes removed), every field kept, empty ones and
// those at the end too, a '\r' dropped.
std::vector<std::string> SplitCommaFields(const std::string& line);

// A header field: the column's name and the unit it is annotated with:
// "x [m]", "x (m)" and "x[m]" are name "x", unit "m"; "x" has no unit.
struct CsvColumn {
  std::string name, unit;
};
CsvColumn ParseCsvColumn(const std::string& field);

}  // namespace eva::internal
