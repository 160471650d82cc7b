#include "eva/eval/ompl_benchmark_db.h"

#include <sqlite3.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <map>

#include "eva/common/error.h"

namespace eva {
namespace {

class Database {
 public:
  explicit Database(const std::string& path) : path_(path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
      const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw Error(path + ": cannot create the database (" + message + ")");
    }
  }
  ~Database() { sqlite3_close(db_); }
  void Execute(const std::string& sql) {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string m = message != nullptr ? message : "?";
      sqlite3_free(message);
      throw Error(path_ + ": " + m);
    }
  }
  // Runs `sql` once per row of `values`, binding them as text or numbers.
  sqlite3_stmt* Prepare(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      throw Error(path_ + ": " + sqlite3_errmsg(db_));
    }
    return s;
  }
  void Step(sqlite3_stmt* s) {
    if (sqlite3_step(s) != SQLITE_DONE) throw Error(path_ + ": " + sqlite3_errmsg(db_));
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void WriteOmplBenchmarkDatabase(const std::string& path, const Suite& suite,
                                const std::vector<RunRecord>& records) {
  if (std::filesystem::exists(path)) throw Error(path + ": already exists");
  Database db(path);
  db.Execute(
      "CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), "
      "totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version "
      "VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed INTEGER, setup "
      "TEXT);"
      "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT "
      "NULL, settings TEXT);"
      "CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY "
      "(name, value));"
      "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid "
      "INTEGER, time REAL, memory REAL, solved BOOLEAN, status ENUM, path_length REAL, "
      "mean_speed REAL, max_speed REAL, min_clearance REAL, jerk_integral REAL, tracking_rmse "
      "REAL, mpcc_solve_median_ms REAL, replans INTEGER, seed INTEGER, sim_wall_time REAL, "
      "FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE, FOREIGN KEY "
      "(plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);"
      "CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time), FOREIGN KEY "
      "(runid) REFERENCES runs(id) ON DELETE CASCADE);"
      "BEGIN;");
  const char* outcomes[] = {"goal", "collision", "stuck", "timeout", "failure"};
  for (int v = 0; v < 5; ++v) {
    db.Execute("INSERT INTO enums VALUES ('status', " + std::to_string(v) + ", " +
               Quote(outcomes[v]) + ");");
  }
  std::map<std::string, int> experiment, planner;
  std::map<std::string, double> total_time;
  std::map<std::string, int> run_count;
  for (const RunRecord& r : records) {
    total_time[r.scenario] += r.summary.sim_wall_s;
    ++run_count[r.scenario];
  }
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S", std::gmtime(&now));
  int id = 0;
  for (const SuiteScenario& s : suite.scenarios) {
    if (run_count.count(s.name) == 0) continue;
    experiment[s.name] = ++id;
    db.Execute(
        "INSERT INTO experiments (id, name, totaltime, timelimit, memorylimit, runcount, "
        "version, hostname, cpuinfo, date, seed, setup) VALUES (" +
        std::to_string(id) + ", " + Quote(s.name) + ", " + std::to_string(total_time[s.name]) +
        ", " + std::to_string(s.options.max_flight_time_s) + ", 0, " +
        std::to_string(run_count[s.name]) + ", 'eva', '', '', " + Quote(date) + ", 0, " +
        Quote(suite.text) + ");");
  }
  id = 0;
  for (const SuiteVariant& v : suite.variants) {
    planner[v.name] = ++id;
    db.Execute("INSERT INTO plannerConfigs (id, name, settings) VALUES (" + std::to_string(id) +
               ", " + Quote("eva_" + v.name) + ", " + Quote(v.config_yaml) + ");");
  }
  sqlite3_stmt* insert = db.Prepare(
      "INSERT INTO runs (experimentid, plannerid, time, memory, solved, status, path_length, "
      "mean_speed, max_speed, min_clearance, jerk_integral, tracking_rmse, "
      "mpcc_solve_median_ms, replans, seed, sim_wall_time) VALUES "
      "(?, ?, ?, 0, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  std::vector<RunRecord> sorted = records;
  std::sort(sorted.begin(), sorted.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
  try {
    for (const RunRecord& r : sorted) {
      if (experiment.count(r.scenario) == 0 || planner.count(r.variant) == 0) {
        throw Error(path + ": run " + std::to_string(r.run_index) +
                    " names a scenario or variant the suite does not have");
      }
      const FlightSummary& s = r.summary;
      int k = 1;
      sqlite3_bind_int(insert, k++, experiment[r.scenario]);
      sqlite3_bind_int(insert, k++, planner[r.variant]);
      sqlite3_bind_double(insert, k++, s.flight_time_s);
      sqlite3_bind_int(insert, k++, s.outcome == FlightOutcome::kGoal);
      sqlite3_bind_int(insert, k++, static_cast<int>(s.outcome));
      for (double v : {s.path_length_m, s.mean_speed_mps, s.max_speed_mps, s.min_clearance_m,
                       s.jerk_integral, s.tracking_rms_m, s.mpcc_solve_ms_median}) {
        sqlite3_bind_double(insert, k++, v);
      }
      sqlite3_bind_int(insert, k++, s.replans);
      sqlite3_bind_int64(insert, k++, r.seed);
      sqlite3_bind_double(insert, k++, s.sim_wall_s);
      db.Step(insert);
    }
  } catch (...) {
    sqlite3_finalize(insert);
    throw;
  }
  sqlite3_finalize(insert);
  db.Execute("COMMIT;");
}

}  // namespace eva
