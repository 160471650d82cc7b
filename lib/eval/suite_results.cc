#include "eva/eval/suite_results.h"

#include <algorithm>
#include <filesystem>

#include "eva/common/atomic_file.h"
#include "eva/eval/ompl_benchmark_db.h"
#include "eva/eval/suite_table.h"

namespace eva {

const std::vector<std::string>& SuiteResultFiles() {
  static const std::vector<std::string> files = {"runs.csv", "table.md", "table.csv", "results.db"};
  return files;
}

std::string WriteSuiteResults(const std::string& dir, const Suite& suite,
                              std::vector<RunRecord> records) {
  namespace fs = std::filesystem;
  std::sort(records.begin(), records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
  for (const std::string& f : SuiteResultFiles()) fs::remove(dir + "/" + f);
  WriteFileAtomically(dir + "/runs.csv", false, RunsCsv(records));
  const std::vector<SuiteTableRow> table = SummarizeRuns(records, &suite);
  WriteFileAtomically(dir + "/table.csv", false, SuiteTableCsv(table));
  const std::string markdown = SuiteTableMarkdown(table);
  WriteFileAtomically(dir + "/table.md", false, markdown);
  WriteFileAtomically(dir + "/results.db", false, [&](const std::string& tmp) {
    fs::remove(tmp);
    WriteOmplBenchmarkDatabase(tmp, suite, records);
  });
  return markdown;
}

}  // namespace eva
