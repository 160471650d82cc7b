// The sqlite3 storage of ROS 2 bags (ros2_storage.h).
#include <sqlite3.h>

#include <filesystem>

#include "eva/common/error.h"
#include "pose_messages.h"
#include "ros2_storage.h"

namespace eva::internal {
namespace {

namespace fs = std::filesystem;

// The URI sqlite3 opens the file at `path` with for reading. A bag in WAL
// mode (rosbag2's "resilient" preset) opened read-only would leave its -wal
// and -shm files beside it, in the user's folder: without a -wal file there
// is nothing but the file to read, and it is opened immutable, which writes
// nothing. With one (a recording not closed, its last messages still
// there), it is opened as it is, to read them.
std::string ReadOnlyUri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      static constexpr char kHex[] = "0123456789ABCDEF";
      uri += '%';
      uri += kHex[static_cast<unsigned char>(c) >> 4];
      uri += kHex[static_cast<unsigned char>(c) & 15];
    } else {
      uri += c;
    }
  }
  std::error_code error;
  return fs::exists(path + "-wal", error) ? uri + "?mode=ro" : uri + "?immutable=1";
}

class SqliteStorage : public Ros2Storage {
 public:
  // Errors name the file `name`.
  SqliteStorage(const std::string& path, const std::string& name)
      : path_(name), db_(nullptr, sqlite3_close) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(ReadOnlyUri(path).c_str(), &db,
                                   SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
    db_.reset(db);
    if (rc != SQLITE_OK) {
      throw Error(path_ + ": not a readable sqlite3 file (" +
                  (db != nullptr ? sqlite3_errmsg(db) : "cannot open") + ")");
    }
    bool has_topics = false, has_messages = false;
    Query("SELECT name FROM sqlite_master WHERE type = 'table'", [&](sqlite3_stmt* s) {
      const std::string table = Text(s, 0);
      has_topics = has_topics || table == "topics";
      has_messages = has_messages || table == "messages";
    });
    if (!has_topics || !has_messages) {
      throw Error(path_ + ": not a ROS 2 bag: the sqlite3 file has no '" +
                  std::string(has_messages ? "topics" : "messages") + "' table");
    }
    Query("SELECT id, name, type, serialization_format FROM topics", [&](sqlite3_stmt* s) {
      Ros2Topic t{Text(s, 1), Ros1TypeName(Text(s, 2)), Text(s, 3)};
      ids_[sqlite3_column_int64(s, 0)] = t.name;
      topics_.push_back(t);
    });
  }
  std::vector<Ros2Topic> Topics() override { return topics_; }
  const std::string& path() const override { return path_; }

  void ForEach(
      const std::set<std::string>& topics, bool in_time_order,
      const std::function<void(const std::string&, int64_t, std::string_view)>& visit) override {
    // The other topics' rows are filtered out by sqlite, which then never
    // reads their data (a camera's images, when a pose topic is read).
    std::string where;
    if (!topics.empty()) {
      for (const auto& [id, name] : ids_) {
        if (topics.count(name) != 0) where += (where.empty() ? "" : ", ") + std::to_string(id);
      }
      if (where.empty()) return;
      where = " WHERE topic_id IN (" + where + ")";
    }
    Query("SELECT topic_id, timestamp, data FROM messages" + where +
              (in_time_order ? " ORDER BY timestamp, id" : ""),
          [&](sqlite3_stmt* s) {
            const std::string& topic = TopicOf(sqlite3_column_int64(s, 0));
            const void* blob = sqlite3_column_blob(s, 2);
            const int size = sqlite3_column_bytes(s, 2);
            visit(topic, sqlite3_column_int64(s, 1),
                  std::string_view(static_cast<const char*>(blob), blob ? size : 0));
          });
  }

  // By sqlite's aggregates, which read no message's data but each topic's
  // first.
  std::map<std::string, StoredTopicStats> Stats() override {
    std::map<std::string, StoredTopicStats> stats;
    Query(
        "SELECT topic_id, count(*), min(timestamp), max(timestamp) FROM messages GROUP BY topic_id",
        [&](sqlite3_stmt* s) {
          StoredTopicStats& t = stats[TopicOf(sqlite3_column_int64(s, 0))];
          t.count = sqlite3_column_int64(s, 1);
          t.first_ns = sqlite3_column_int64(s, 2);
          t.last_ns = sqlite3_column_int64(s, 3);
        });
    Query(
        "SELECT topic_id, data FROM messages WHERE id IN "
        "(SELECT min(id) FROM messages GROUP BY topic_id)",
        [&](sqlite3_stmt* s) {
          const void* blob = sqlite3_column_blob(s, 1);
          const int size = sqlite3_column_bytes(s, 1);
          stats[TopicOf(sqlite3_column_int64(s, 0))].compressed =
              IsZstd(std::string_view(static_cast<const char*>(blob), blob ? size : 0));
        });
    return stats;
  }

 private:
  const std::string& TopicOf(int64_t id) const {
    const auto it = ids_.find(id);
    if (it == ids_.end()) {
      throw Error(path_ + ": a message of topic id " + std::to_string(id) + ", which no topic has");
    }
    return it->second;
  }
  static std::string Text(sqlite3_stmt* s, int column) {
    const unsigned char* t = sqlite3_column_text(s, column);
    return t != nullptr ? reinterpret_cast<const char*>(t) : "";
  }
  void Query(const std::string& sql, const std::function<void(sqlite3_stmt*)>& row) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db_.get());
      sqlite3_finalize(s);
      throw Error(path_ + ": not a readable ROS 2 bag (" + why + ")");
    }
    int rc;
    try {
      while ((rc = sqlite3_step(s)) == SQLITE_ROW) row(s);
    } catch (...) {
      sqlite3_finalize(s);
      throw;
    }
    const std::string why = sqlite3_errmsg(db_.get());
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw Error(path_ + ": a corrupt sqlite3 file (" + why + ")");
  }

  std::string path_;
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> db_;
  std::map<int64_t, std::string> ids_;
  std::vector<Ros2Topic> topics_;
};

}  // namespace

std::unique_ptr<Ros2Storage> OpenSqliteStorage(const std::string& path, const std::string& name) {
  return std::make_unique<SqliteStorage>(path, name);
}

}  // namespace eva::internal
