#include "ulog.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <sstream>

#include "byte_reader.h"
#include "eva/common/error.h"
#include "eva/common/mapped_file.h"

namespace eva::internal {
namespace {

constexpr uint8_t kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};

size_t BasicTypeSize(const std::string& type) {
  static const std::map<std::string, size_t> sizes = {
      {"int8_t", 1},  {"uint8_t", 1},  {"int16_t", 2}, {"uint16_t", 2},
      {"int32_t", 4}, {"uint32_t", 4}, {"int64_t", 8}, {"uint64_t", 8},
      {"float", 4},   {"double", 8},   {"bool", 1},    {"char", 1}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

double ValueAt(const char* p, const std::string& type) {
  const auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  if (type == "float") return get(float{});
  if (type == "double") return get(double{});
  if (type == "int8_t") return get(int8_t{});
  if (type == "uint8_t" || type == "bool" || type == "char") return get(uint8_t{});
  if (type == "int16_t") return get(int16_t{});
  if (type == "uint16_t") return get(uint16_t{});
  if (type == "int32_t") return get(int32_t{});
  if (type == "uint32_t") return get(uint32_t{});
  if (type == "int64_t") return get(int64_t{});
  return get(uint64_t{});
}

// A format as written: "type name" per field, types basic or other formats.
struct FormatField {
  std::string type;
  int array = 0;  // 0: not an array.
  std::string name;
};
using Formats = std::map<std::string, std::vector<FormatField>>;

std::string Trimmed(std::string_view s) {
  std::string t(s);
  while (!t.empty() && t.back() == '\0') t.pop_back();
  return t;
}

class UlogParser {
 public:
  // `bytes` must outlive the parser.
  UlogParser(const std::string& path, std::string_view bytes, bool keep_truncated)
      : path_(path), bytes_(bytes), keep_truncated_(keep_truncated) {}

  UlogFile Parse() {
    ByteReader r(bytes_, path_);
    if (bytes_.size() < 16 || std::memcmp(bytes_.data(), kMagic, sizeof(kMagic)) != 0) {
      throw Error(path_ + ": not a ULog file (no ULog header)");
    }
    r.Skip(7);
    file_.version = r.U8();
    file_.start_us = r.U64();
    file_.last_us = file_.start_us;
    std::vector<uint64_t> appended_offsets;
    // Definitions: until the first subscription or logged string.
    bool first = true;
    while (!r.done()) {
      const size_t at = r.position();
      if (r.left() < 3) Truncated(at, 3);
      const uint16_t size = r.U16();
      const char type = static_cast<char>(r.U8());
      if (type == 'A' || type == 'L' || type == 'C') {
        r.Seek(at);
        break;
      }
      if (size > r.left()) Truncated(at, size + 3);
      ByteReader m(r.Bytes(size), Where(at, type));
      if (type == 'B') {
        if (!first) throw Error(Where(at, type) + ": the flag bits must be the first message");
        m.Skip(8);  // Compatible flags: nothing to do for any of them.
        uint8_t incompatible[8];
        for (uint8_t& f : incompatible) f = m.U8();
        if ((incompatible[0] & ~1) != 0 ||
            std::any_of(incompatible + 1, incompatible + 8, [](uint8_t f) { return f != 0; })) {
          throw Error(Where(at, type) + ": an incompatible flag eva does not know is set");
        }
        file_.appended = (incompatible[0] & 1) != 0;
        for (int k = 0; k < 3; ++k) {
          const uint64_t offset = m.U64();
          if (offset != 0) appended_offsets.push_back(offset);
        }
      } else {
        Definition(type, &m, at);
      }
      first = false;
    }
    // Data: up to each appended offset, then from it.
    if (file_.appended) {
      for (uint64_t offset : appended_offsets) {
        if (offset > bytes_.size()) {  // Cut before its appended data.
          if (!keep_truncated_) {
            throw Error(path_ + ": truncated: the flag bits place appended data at byte " +
                        std::to_string(offset) + ", past the end of the file (" +
                        std::to_string(bytes_.size()) +
                        " bytes; --skip-bad-rows keeps what comes before)");
          }
          file_.truncated = true;
          break;
        }
        if (offset < r.position()) {
          throw Error(path_ + ": an appended-data offset (" + std::to_string(offset) +
                      ") lies outside the data section");
        }
        ReadData(&r, static_cast<size_t>(offset));
        r.Seek(static_cast<size_t>(offset));
      }
    }
    ReadData(&r, bytes_.size());
    for (auto& [id, s] : subscriptions_) Keep(std::move(s.series));
    return std::move(file_);
  }

 private:
  std::string Where(size_t at, char type) const {
    return path_ + ": message '" + std::string(1, type) + "' at byte " + std::to_string(at);
  }
  // In the data section with keep_truncated, a cut ends the read (Cut);
  // anything else cut short is an error.
  void Truncated(size_t at, size_t need) {
    if (keep_truncated_ && in_data_) {
      file_.truncated = true;
      throw Cut{};
    }
    throw Error(path_ + ": truncated: the message at byte " + std::to_string(at) + " needs " +
                std::to_string(need) + " bytes, " + std::to_string(bytes_.size() - at) +
                " are left (--skip-bad-rows keeps what comes before)");
  }
  struct Cut {};

  // "type name" key of an info or parameter message, and its value as text.
  std::pair<std::string, std::string> KeyValue(ByteReader* m) {
    const uint8_t key_length = m->U8();
    const std::string key(m->Bytes(key_length));
    const std::string_view value = m->Bytes(m->left());
    const size_t space = key.find(' ');
    if (space == std::string::npos) m->Fail("a key without a type ('" + key + "')");
    const std::string type = key.substr(0, space), name = key.substr(space + 1);
    if (type.rfind("char[", 0) == 0) return {name, Trimmed(value)};
    const size_t size = BasicTypeSize(type);
    if (size == 0 || value.size() != size)
      return {name, "(" + std::to_string(value.size()) + " bytes)"};
    const double v = ValueAt(value.data(), type);
    char text[64];
    if (type == "float" || type == "double") {
      std::snprintf(text, sizeof(text), "%.9g", v);
    } else {
      std::snprintf(text, sizeof(text), "%.0f", v);
    }
    return {name, text};
  }

  void Definition(char type, ByteReader* m, size_t at) {
    switch (type) {
      case 'F': {
        const std::string text = Trimmed(m->Bytes(m->left()));
        const size_t colon = text.find(':');
        if (colon == std::string::npos) m->Fail("a format without ':'");
        std::vector<FormatField> fields;
        std::stringstream list(text.substr(colon + 1));
        for (std::string field; std::getline(list, field, ';');) {
          if (field.empty()) continue;
          const size_t space = field.find(' ');
          if (space == std::string::npos) m->Fail("a field without a name ('" + field + "')");
          FormatField f;
          f.type = field.substr(0, space);
          f.name = field.substr(space + 1);
          const size_t bracket = f.type.find('[');
          if (bracket != std::string::npos) {
            const size_t close = f.type.find(']', bracket);
            try {
              f.array = std::stoi(f.type.substr(bracket + 1, close - bracket - 1));
            } catch (const std::exception&) {
              m->Fail("a bad array size in '" + field + "'");
            }
            if (f.array <= 0 || f.array > 65535) m->Fail("a bad array size in '" + field + "'");
            f.type = f.type.substr(0, bracket);
          }
          fields.push_back(f);
        }
        formats_[text.substr(0, colon)] = fields;
        break;
      }
      case 'I': {
        const auto [key, value] = KeyValue(m);
        file_.info[key] = value;
        break;
      }
      case 'M': {
        m->U8();  // is_continued
        const auto kv = KeyValue(m);
        ++file_.info_multiple[kv.first];
        break;
      }
      case 'P': {
        const auto [key, value] = KeyValue(m);
        if (in_data_) {
          ++file_.changed_parameters;
        } else {
          try {
            file_.parameters[key] = std::stod(value);
          } catch (const std::exception&) {
            m->Fail("a parameter whose value is not a number");
          }
        }
        break;
      }
      case 'Q':
        m->U8();  // default types
        KeyValue(m);
        ++file_.default_parameters;
        break;
      default:
        (void)at;  // Unknown definitions are skipped, as the format allows.
        break;
    }
  }

  // Flattens format `type` into `out` (pyulog's names), at `offset`.
  void Flatten(const std::string& type, const std::string& prefix, int depth, size_t* offset,
               std::vector<UlogField>* out, const std::string& where) {
    const auto it = formats_.find(type);
    if (it == formats_.end()) {
      throw Error(where + ": no format defines the type '" + type + "'");
    }
    if (depth > 16) throw Error(where + ": formats nested more than 16 deep (a cycle?)");
    for (const FormatField& f : it->second) {
      const size_t basic = BasicTypeSize(f.type);
      const int n = std::max(1, f.array);
      for (int k = 0; k < n; ++k) {
        const std::string name =
            prefix + f.name + (f.array > 0 ? "[" + std::to_string(k) + "]" : std::string());
        if (basic > 0) {
          out->push_back({name, f.type, *offset, basic});
          *offset += basic;
        } else if (formats_.count(f.type) == 0) {
          throw Error(where + ": the field '" + f.name + "' of '" + type + "' has the type '" +
                      f.type + "', which no format defines");
        } else {
          Flatten(f.type, name + ".", depth + 1, offset, out, where);
        }
      }
    }
  }

  void Subscribe(ByteReader* m, size_t at) {
    const int multi_id = m->U8();
    const uint16_t msg_id = m->U16();
    const std::string name = Trimmed(m->Bytes(m->left()));
    Subscription s;
    s.series.name = name;
    s.series.multi_id = multi_id;
    size_t offset = 0;
    Flatten(name, "", 0, &offset, &s.series.fields, Where(at, 'A') + " (topic '" + name + "')");
    s.max_size = offset;
    while (!s.series.fields.empty() && s.series.fields.back().name.rfind("_padding", 0) == 0) {
      s.series.fields.pop_back();
    }
    s.series.sample_size =
        s.series.fields.empty() ? 0 : s.series.fields.back().offset + s.series.fields.back().size;
    const UlogField* t = s.series.Field("timestamp");
    if (t == nullptr || t->type != "uint64_t") {
      throw Error(Where(at, 'A') + ": the topic '" + name + "' has no uint64_t timestamp");
    }
    s.timestamp_offset = t->offset;
    const auto old = subscriptions_.find(msg_id);
    if (old != subscriptions_.end()) {
      Keep(std::move(old->second.series));
      subscriptions_.erase(old);
    }
    subscriptions_.emplace(msg_id, std::move(s));
  }

  // Series of the same topic and instance are one (a topic subscribed again).
  void Keep(UlogSeries series) {
    for (UlogSeries& s : file_.series) {
      if (s.name == series.name && s.multi_id == series.multi_id &&
          s.sample_size == series.sample_size) {
        s.samples += series.samples;
        return;
      }
    }
    file_.series.push_back(std::move(series));
  }

  void ReadData(ByteReader* r, size_t until) {
    in_data_ = true;
    try {
      while (r->position() < until) {
        const size_t at = r->position();
        if (r->left() < 3) Truncated(at, 3);
        const uint16_t size = r->U16();
        const char type = static_cast<char>(r->U8());
        if (size > r->left()) Truncated(at, size + 3);
        if (r->position() + size > until) {  // Cut by appended data.
          r->Seek(until);
          break;
        }
        ByteReader m(r->Bytes(size), Where(at, type));
        Data(type, &m, at);
      }
    } catch (const Cut&) {
      r->Seek(bytes_.size());
    }
  }

  void Data(char type, ByteReader* m, size_t at) {
    switch (type) {
      case 'A':
        Subscribe(m, at);
        break;
      case 'R': {
        const auto it = subscriptions_.find(m->U16());
        if (it != subscriptions_.end()) {
          Keep(std::move(it->second.series));
          subscriptions_.erase(it);
        }
        break;
      }
      case 'D': {
        const uint16_t msg_id = m->U16();
        const auto it = subscriptions_.find(msg_id);
        if (it == subscriptions_.end()) {
          ++file_.corrupt_messages;  // No subscription: pyulog warns and goes on.
          break;
        }
        Subscription& s = it->second;
        const size_t size = m->left();
        if (size < s.series.sample_size || size > s.max_size) {
          ++file_.corrupt_messages;
          break;
        }
        const std::string_view sample = m->Bytes(s.series.sample_size);
        s.series.samples.append(sample);
        uint64_t t = 0;
        std::memcpy(&t, sample.data() + s.timestamp_offset, sizeof(t));
        file_.last_us = std::max(file_.last_us, t);
        break;
      }
      case 'L':
      case 'C': {
        UlogLoggedString s;
        const uint8_t level = m->U8();
        s.level = level >= '0' && level <= '7' ? level - '0' : -1;
        if (type == 'C') s.tag = m->U16();
        s.timestamp_us = m->U64();
        s.text = Trimmed(m->Bytes(m->left()));
        file_.logged.push_back(std::move(s));
        break;
      }
      case 'O':
        file_.dropouts.push_back({file_.last_us, m->U16()});
        break;
      case 'S':
        break;
      default:
        Definition(type, m, at);
        break;
    }
  }

  struct Subscription {
    UlogSeries series;
    size_t max_size = 0;  // With the trailing padding.
    size_t timestamp_offset = 0;
  };

  const std::string path_;
  const std::string_view bytes_;
  const bool keep_truncated_;
  UlogFile file_;
  Formats formats_;
  std::map<uint16_t, Subscription> subscriptions_;
  bool in_data_ = false;
};

}  // namespace

const UlogField* UlogSeries::Field(const std::string& field_name) const {
  for (const UlogField& f : fields) {
    if (f.name == field_name) return &f;
  }
  return nullptr;
}

double UlogSeries::Value(size_t i, const UlogField& field) const {
  return ValueAt(samples.data() + i * sample_size + field.offset, field.type);
}

uint64_t UlogSeries::Timestamp(size_t i) const {
  uint64_t t = 0;
  std::memcpy(&t, samples.data() + i * sample_size + Field("timestamp")->offset, sizeof(t));
  return t;
}

UlogFile ReadUlog(const std::string& path, bool keep_truncated) {
  const MappedFile file(path);
  if (!file.ok()) throw Error(path + ": cannot open the ULog file");
  return UlogParser(path, file.bytes(), keep_truncated).Parse();
}

const UlogSeries* FindUlogSeries(const UlogFile& file, const std::string& name, int multi_id) {
  for (const UlogSeries& s : file.series) {
    if (s.name == name && s.multi_id == multi_id) return &s;
  }
  return nullptr;
}

std::string UlogLevelName(int level) {
  static const char* kNames[] = {"EMERGENCY", "ALERT",  "CRITICAL", "ERROR",
                                 "WARNING",   "NOTICE", "INFO",     "DEBUG"};
  return level >= 0 && level < 8 ? kNames[level] : "UNKNOWN";
}

}  // namespace eva::internal
