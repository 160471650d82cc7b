// Flight logs with the defects real files have, made from the real files in
// tests/data/logs: a cut ULog, a ULog format naming a type no format
// defines, MCAP chunks with a wrong CRC, an impossible length or a frame
// that does not decompress, sqlite3 bags without their table or their file,
// a CDR message shorter than its type, and a TF tree cut in two. Shared by
// the readers' tests (eva::Error) and the CLI's bad-input catalogue (exit 2).
#pragma once

#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace eva::test {

struct CorruptLog {
  std::string name;      // What is wrong.
  std::string path;      // The file (or bag folder).
  std::string topic;     // Read with this topic.
  std::string expected;  // The error names this.
  // Whether what is wrong is the file itself, so that `eva log info` fails
  // too (not for a missing topic or TF chain, nor for a cut ULog, whose
  // info reports what comes before the cut).
  bool whole_file = true;
};

// Runs a script of tests/data with Debian's python3; its exit code.
inline int RunPython(const std::string& script, const std::string& args) {
  return std::system(
      ("/usr/bin/python3 '" + SourcePath("tests/data/" + script) + "' " + args).c_str());
}

// The first chunk record of an MCAP file (walking the records after the
// 8-byte magic: opcode u8, length u64).
inline size_t FirstMcapChunk(const std::string& bytes) {
  for (size_t at = 8; at + 9 <= bytes.size();) {
    uint64_t length = 0;
    std::memcpy(&length, bytes.data() + at + 1, 8);
    if (bytes[at] == 0x06) return at;
    at += 9 + length;
  }
  return std::string::npos;
}

// Runs `sql` on a sqlite3 file; false on failure.
inline bool RunSql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  const bool ok = sqlite3_open(db_path.c_str(), &db) == SQLITE_OK &&
                  sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK;
  sqlite3_close(db);
  return ok;
}

// Replaces the first `from` by `to` in the data of every message of `topic`
// of a ROS 2 sqlite3 bag; the number of messages changed.
inline int ReplaceInMessages(const std::string& db_path, const std::string& topic,
                             const std::string& from, const std::string& to) {
  sqlite3* db = nullptr;
  if (sqlite3_open(db_path.c_str(), &db) != SQLITE_OK) return 0;
  sqlite3_stmt* select = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT messages.id, data FROM messages JOIN topics ON topic_id = topics.id "
                     "WHERE topics.name = ?",
                     -1, &select, nullptr);
  sqlite3_bind_text(select, 1, topic.c_str(), -1, SQLITE_TRANSIENT);
  std::vector<std::pair<int64_t, std::string>> rows;
  while (sqlite3_step(select) == SQLITE_ROW) {
    rows.emplace_back(sqlite3_column_int64(select, 0),
                      std::string(static_cast<const char*>(sqlite3_column_blob(select, 1)),
                                  static_cast<size_t>(sqlite3_column_bytes(select, 1))));
  }
  sqlite3_finalize(select);
  int changed = 0;
  for (auto& [id, data] : rows) {
    const size_t at = data.find(from);
    if (at == std::string::npos) continue;
    data.replace(at, from.size(), to);
    sqlite3_stmt* update = nullptr;
    sqlite3_prepare_v2(db, "UPDATE messages SET data = ? WHERE id = ?", -1, &update, nullptr);
    sqlite3_bind_blob(update, 1, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(update, 2, id);
    if (sqlite3_step(update) == SQLITE_DONE) ++changed;
    sqlite3_finalize(update);
  }
  sqlite3_close(db);
  return changed;
}

// Writes the catalogue into `dir` (which must exist).
inline std::vector<CorruptLog> WriteCorruptLogs(const std::string& dir) {
  namespace fs = std::filesystem;
  const auto write = [&](const std::string& name, const std::string& data) {
    std::ofstream(dir + "/" + name, std::ios::binary) << data;
    return dir + "/" + name;
  };
  std::vector<CorruptLog> logs;
  // PX4 ULog.
  const std::string ulog = Slurp(SourcePath("tests/data/logs/px4_sample.ulg"));
  logs.push_back({"truncated ULog", write("cut.ulg", ulog.substr(0, ulog.size() / 2)), "",
                  "cut.ulg: truncated: the message at byte", false});
  std::string unknown = ulog;
  const size_t nested = unknown.find("position_setpoint previous");
  if (nested != std::string::npos) unknown.replace(nested, 17, "position_setpoinX");
  logs.push_back({"ULog type no format defines", write("unknown_type.ulg", unknown), "",
                  "has the type 'position_setpoinX', which no format defines"});
  logs.push_back({"ULog topic not in the log", SourcePath("tests/data/logs/px4_sample.ulg"),
                  "vehicle_odometry",
                  "no topic 'vehicle_odometry:0' in the ULog file; topics with samples: "
                  "vehicle_attitude:0 (6461)",
                  false});
  // MCAP, with its chunk's CRC written (recompress_mcap.py), then damaged.
  const std::string zstd = dir + "/zstd.mcap";
  RunPython("recompress_mcap.py",
            "'" + SourcePath("tests/data/logs/evo_nav2_turtlebot.mcap") + "' '" + zstd + "' zstd");
  const std::string mcap = Slurp(zstd);
  const size_t chunk = FirstMcapChunk(mcap);
  if (chunk != std::string::npos) {
    std::string crc = mcap;
    crc[chunk + 9 + 24] ^= 0x5a;  // The chunk's uncompressed_crc.
    logs.push_back({"MCAP chunk CRC", write("crc.mcap", crc), "/odom",
                    "crc.mcap: record at byte 58 (chunk): the chunk's CRC does not match"});
    std::string length = mcap;
    length[chunk + 8] = 0x10;  // The record length's top byte: 2^60 bytes.
    logs.push_back({"MCAP record length", write("length.mcap", length), "/odom",
                    "length.mcap: an impossible record length"});
    std::string frame = mcap;
    frame.replace(chunk + 9 + 28 + 4 + 4 + 8, 4, "XXXX");  // After "zstd" and the length.
    logs.push_back({"MCAP zstd chunk", write("frame.mcap", frame), "/odom",
                    "frame.mcap: record at byte 58 (chunk): the zstd chunk does not decompress"});
  }
  logs.push_back({"MCAP file without its magic", write("garbage.mcap", "hello, not a bag"), "/odom",
                  "garbage.mcap: not an MCAP file (no MCAP magic at its start)"});
  // ROS 2 sqlite3 bags.
  logs.push_back({"empty .db3", write("empty.db3", ""), "/tf:odom.base_link",
                  "empty.db3: an empty file, not a ROS 2 bag (sqlite3 or MCAP)"});
  const std::string tf = SourcePath("tests/data/logs/evo_tf_example");
  const auto copy = [&](const std::string& name) {
    fs::copy(tf, dir + "/" + name);
    return dir + "/" + name;
  };
  const std::string no_messages = copy("no_messages");
  RunSql(no_messages + "/tf_example.db3", "DROP TABLE messages");
  logs.push_back({".db3 without messages", no_messages + "/tf_example.db3", "/tf:odom.base_link",
                  "tf_example.db3: not a ROS 2 bag: the sqlite3 file has no 'messages' table"});
  fs::create_directories(dir + "/missing_file");
  fs::copy_file(tf + "/metadata.yaml", dir + "/missing_file/metadata.yaml");
  logs.push_back({"metadata.yaml naming a missing file", dir + "/missing_file",
                  "/tf:odom.base_link",
                  "metadata.yaml: names the file 'tf_example.db3', which is missing"});
  const std::string short_message = copy("short_message");
  RunSql(
      short_message + "/tf_example.db3",
      "UPDATE messages SET data = substr(data, 1, 30) WHERE id = (SELECT min(id) FROM messages)");
  logs.push_back({"CDR shorter than its type", short_message, "/tf:odom.base_link",
                  "(tf2_msgs/TFMessage): shorter than its type"});
  // The static transform's parent renamed (same length): base_link then
  // hangs from a frame that odom does not reach.
  const std::string cut_tree = copy("cut_tree");
  ReplaceInMessages(cut_tree + "/tf_example.db3", "/tf_static", "base_footprint", "camera_mount_x");
  logs.push_back({"TF chain that does not connect", cut_tree, "/tf:odom.base_link",
                  "the TF chain from 'odom' to 'base_link' does not connect; the bag's TF holds "
                  "the frames base_footprint, base_link, camera_mount_x, odom",
                  false});
  return logs;
}

}  // namespace eva::test
