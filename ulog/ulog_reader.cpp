#include "ulog_reader.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace nnfc::ulog {

namespace {

constexpr uint8_t kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};

struct TypeName {
  const char* name;
  BaseType type;
};
constexpr TypeName kTypes[] = {
    {"int8_t", BaseType::Int8},     {"uint8_t", BaseType::UInt8},   {"int16_t", BaseType::Int16},
    {"uint16_t", BaseType::UInt16}, {"int32_t", BaseType::Int32},   {"uint32_t", BaseType::UInt32},
    {"int64_t", BaseType::Int64},   {"uint64_t", BaseType::UInt64}, {"float", BaseType::Float},
    {"double", BaseType::Double},   {"bool", BaseType::Bool},       {"char", BaseType::Char},
};

std::optional<BaseType> builtin(std::string_view name) {
  for (const auto& t : kTypes)
    if (name == t.name) return t.type;
  return std::nullopt;
}

template <class T>
T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double load_number(BaseType t, const uint8_t* p) {
  switch (t) {
    case BaseType::Int8:
      return load<int8_t>(p);
    case BaseType::UInt8:
      return load<uint8_t>(p);
    case BaseType::Int16:
      return load<int16_t>(p);
    case BaseType::UInt16:
      return load<uint16_t>(p);
    case BaseType::Int32:
      return load<int32_t>(p);
    case BaseType::UInt32:
      return load<uint32_t>(p);
    case BaseType::Int64:
      return static_cast<double>(load<int64_t>(p));
    case BaseType::UInt64:
      return static_cast<double>(load<uint64_t>(p));
    case BaseType::Float:
      return load<float>(p);
    case BaseType::Double:
      return load<double>(p);
    case BaseType::Bool:
      return p[0] != 0 ? 1.0 : 0.0;
    case BaseType::Char:
      return p[0];
    case BaseType::Nested:
      break;
  }
  throw std::logic_error("ulog: load_number on a nested field");
}

// "float[4]" -> ("float", 4); "uint64_t" -> ("uint64_t", 0). Returns false if malformed.
bool split_array(std::string_view t, std::string_view& base, uint32_t& len) {
  const size_t open = t.find('[');
  if (open == std::string_view::npos) {
    base = t;
    len = 0;
    return !t.empty();
  }
  if (t.back() != ']' || open == 0 || open + 2 >= t.size()) return false;
  base = t.substr(0, open);
  uint64_t n = 0;
  for (char c : t.substr(open + 1, t.size() - open - 2)) {
    if (c < '0' || c > '9') return false;
    n = n * 10 + static_cast<uint64_t>(c - '0');
    if (n > 65535) return false;
  }
  len = static_cast<uint32_t>(n);
  return len > 0;
}

// "type name" key of an info or parameter message.
bool split_key(std::string_view key, std::string_view& type, std::string_view& name) {
  const size_t sp = key.find(' ');
  if (sp == std::string_view::npos || sp == 0 || sp + 1 >= key.size()) return false;
  type = key.substr(0, sp);
  name = key.substr(sp + 1);
  return true;
}

}  // namespace

uint32_t base_type_size(BaseType t) {
  switch (t) {
    case BaseType::Int8:
    case BaseType::UInt8:
    case BaseType::Bool:
    case BaseType::Char:
      return 1;
    case BaseType::Int16:
    case BaseType::UInt16:
      return 2;
    case BaseType::Int32:
    case BaseType::UInt32:
    case BaseType::Float:
      return 4;
    case BaseType::Int64:
    case BaseType::UInt64:
    case BaseType::Double:
      return 8;
    case BaseType::Nested:
      return 0;
  }
  return 0;
}

// ---- InfoValue ----

std::string InfoValue::as_string() const {
  if (type.rfind("char[", 0) != 0) throw std::runtime_error("ulog: info value of type " + type + " is not a string");
  return std::string(bytes.begin(), bytes.end());
}

int64_t InfoValue::as_int() const {
  const auto t = builtin(type);
  if (!t || *t == BaseType::Float || *t == BaseType::Double || *t == BaseType::Char)
    throw std::runtime_error("ulog: info value of type " + type + " is not an integer");
  if (bytes.size() != base_type_size(*t))
    throw std::runtime_error("ulog: info value of type " + type + " has the wrong size");
  if (*t == BaseType::UInt64) return static_cast<int64_t>(load<uint64_t>(bytes.data()));
  if (*t == BaseType::Int64) return load<int64_t>(bytes.data());
  return static_cast<int64_t>(load_number(*t, bytes.data()));
}

double InfoValue::as_double() const {
  const auto t = builtin(type);
  if (!t || *t == BaseType::Char) throw std::runtime_error("ulog: info value of type " + type + " is not a number");
  if (bytes.size() != base_type_size(*t))
    throw std::runtime_error("ulog: info value of type " + type + " has the wrong size");
  return load_number(*t, bytes.data());
}

// ---- Topic ----

uint64_t Topic::timestamp_us(size_t i) const { return load<uint64_t>(data_.data() + i * format_->size + ts_offset_); }

bool Topic::has(std::string_view path) const {
  for (const auto& l : leaves_)
    if (l.path == path) return true;
  return false;
}

const Leaf& Topic::leaf(std::string_view path) const {
  for (const auto& l : leaves_)
    if (l.path == path) return l;
  throw std::runtime_error("ulog: topic " + name_ + " has no field '" + std::string(path) + "'");
}

double Topic::value(size_t i, const Leaf& l) const {
  if (l.string_len != 0) throw std::runtime_error("ulog: field " + name_ + "." + l.path + " is a string");
  return load_number(l.type, data_.data() + i * format_->size + l.offset);
}

std::string Topic::string_value(size_t i, const Leaf& l) const {
  if (l.string_len == 0) throw std::runtime_error("ulog: field " + name_ + "." + l.path + " is not a string");
  const char* p = reinterpret_cast<const char*>(data_.data() + i * format_->size + l.offset);
  size_t n = l.string_len;
  while (n > 0 && p[n - 1] == '\0') --n;
  return std::string(p, n);
}

std::vector<double> Topic::series(std::string_view path) const {
  const Leaf& l = leaf(path);
  std::vector<double> out(count_);
  for (size_t i = 0; i < count_; ++i) out[i] = value(i, l);
  return out;
}

std::vector<double> Topic::times_s() const {
  std::vector<double> out(count_);
  for (size_t i = 0; i < count_; ++i) out[i] = static_cast<double>(timestamp_us(i)) * 1e-6;
  return out;
}

// ---- Log ----

const Topic* Log::find(std::string_view name, uint8_t multi_id) const {
  for (const auto& t : topics_)
    if (t.name_ == name && t.multi_id_ == multi_id) return &t;
  return nullptr;
}

const Topic& Log::topic(std::string_view name, uint8_t multi_id) const {
  const Topic* t = find(name, multi_id);
  if (t == nullptr)
    throw std::runtime_error(source_ + ": no topic " + std::string(name) + " (multi id " + std::to_string(multi_id) +
                             ")");
  return *t;
}

Log Log::read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error(path + ": cannot read its size");
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) throw std::runtime_error(path + ": read error");
  return parse(bytes, path);
}

namespace {

struct Cursor {
  const uint8_t* p;
  size_t n;
  size_t pos = 0;
  bool take(size_t k, const uint8_t*& out) {
    if (k > n - pos) return false;
    out = p + pos;
    pos += k;
    return true;
  }
  const uint8_t* here() const { return p + pos; }
  size_t left() const { return n - pos; }
  std::string_view rest() const { return {reinterpret_cast<const char*>(p + pos), n - pos}; }
};

[[noreturn]] void fail_at(const std::string& source, size_t offset, const std::string& what) {
  throw std::runtime_error(source + ": offset " + std::to_string(offset) + ": " + what);
}

// One message's payload being read: type, offset in the file (for errors), and a cursor over its bytes.
struct Message {
  const std::string& source;
  uint8_t type;
  size_t at;
  Cursor c;
  [[noreturn]] void fail(const std::string& what) const { fail_at(source, at, what); }
  const uint8_t* need(size_t k, const char* what) {
    const uint8_t* p = nullptr;
    if (!c.take(k, p)) fail(std::string("message '") + static_cast<char>(type) + "' too short for " + what);
    return p;
  }
  std::string_view key() {  // uint8 key length, then the key ("type name")
    const uint8_t key_len = *need(1, "its key length");
    const uint8_t* k = need(key_len, "its key");
    return std::string_view(reinterpret_cast<const char*>(k), key_len);
  }
};

}  // namespace

// Log::parse in pieces: the header, the message framing (appended-data boundaries, a cut-off end), and one
// handler per message type; formats are resolved and flattened into leaves when a topic is added.
class Log::Parser {
 public:
  Parser(std::span<const uint8_t> bytes, const std::string& source) : bytes_(bytes), source_(source) {
    log_.source_ = source;
  }

  Log run() {
    read_header();
    size_t pos = 16;
    while (pos < bytes_.size())
      if (!next_message(pos)) break;
    return std::move(log_);
  }

 private:
  [[noreturn]] void fail(size_t offset, const std::string& what) const { fail_at(source_, offset, what); }

  void read_header() {
    if (bytes_.size() < 16) fail(0, "too short for a ULog header (" + std::to_string(bytes_.size()) + " bytes)");
    if (std::memcmp(bytes_.data(), kMagic, 7) != 0) fail(0, "not a ULog file (bad magic)");
    log_.version_ = bytes_[7];
    log_.start_us_ = load<uint64_t>(bytes_.data() + 8);
  }

  // The first appended-data offset after `at`, or the end of the file.
  size_t next_boundary(size_t at) const {
    size_t b = bytes_.size();
    for (uint64_t o : appended_)
      if (o > at && o < b) b = static_cast<size_t>(o);
    return b;
  }

  // Frames and handles the message at `pos` and moves past it (or to the next boundary); false at a
  // cut-off end.
  bool next_message(size_t& pos) {
    const size_t end = bytes_.size();
    const size_t boundary = next_boundary(pos);
    if (boundary - pos < 3) {
      if (boundary == end) {
        log_.truncated_ = true;
        return false;
      }
      pos = boundary;
      return true;
    }
    const uint16_t msg_size = load<uint16_t>(bytes_.data() + pos);
    const uint8_t type = bytes_[pos + 2];
    if (msg_size > boundary - pos - 3) {
      if (boundary == end) {  // the log was cut off inside this message
        log_.truncated_ = true;
        return false;
      }
      pos = boundary;  // appended data starts here
      return true;
    }
    Message m{source_, type, pos, Cursor{bytes_.data() + pos + 3, msg_size}};
    pos += 3 + msg_size;
    const bool was_first = first_;
    first_ = false;
    handle(m, was_first);
    return true;
  }

  void handle(Message& m, bool was_first) {
    switch (m.type) {
      case 'B':
        return flag_bits(m, was_first);
      case 'F':
        return format(m);
      case 'I':
        return info(m);
      case 'M':
        return info_multi(m);
      case 'P':
        return parameter(m);
      case 'Q':
        return default_parameter(m);
      case 'A':
        return add_logged(m);
      case 'R':
        return remove_logged(m);
      case 'D':
        return data(m);
      case 'L':
      case 'C':
        return logged_string(m);
      case 'S':
        return sync(m);
      case 'O':
        return dropout(m);
      default:
        ++log_.unknown_count_;
        return;  // the format says: skip what you do not know
    }
  }

  void flag_bits(Message& m, bool was_first) {
    if (!was_first) m.fail("flag bits message not directly after the header");
    std::memcpy(log_.compat_.data(), m.need(8, "compat flags"), 8);
    std::memcpy(log_.incompat_.data(), m.need(8, "incompat flags"), 8);
    for (int i = 0; i < 3; ++i) appended_.push_back(load<uint64_t>(m.need(8, "appended offsets")));
    for (int i = 0; i < 8; ++i) {
      const uint8_t known = i == 0 ? 0x01 : 0x00;  // bit 0: data appended
      if ((log_.incompat_[i] & ~known) != 0)
        m.fail("unknown incompatible flag bits in byte " + std::to_string(i) + ": this log cannot be read safely");
    }
    if ((log_.incompat_[0] & 1) == 0) appended_.clear();
  }

  // 'F': "name:type field;type[n] field;..."
  void format(Message& m) {
    const std::string_view s = m.c.rest();
    const size_t colon = s.find(':');
    if (colon == std::string_view::npos || colon == 0) m.fail("format message without 'name:'");
    FormatDef f;
    f.name = std::string(s.substr(0, colon));
    std::string_view rest = s.substr(colon + 1);
    while (!rest.empty()) {
      const size_t semi = rest.find(';');
      std::string_view item = rest.substr(0, semi);
      rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
      while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
      while (!item.empty() && (item.back() == ' ' || item.back() == '\0')) item.remove_suffix(1);
      if (item.empty()) continue;
      f.fields.push_back(field(m, f.name, item));
    }
    if (f.fields.empty()) m.fail("format '" + f.name + "' has no fields");
    // Topics keep pointers to their formats: a second definition would change what their data means.
    if (log_.formats_.count(f.name) != 0) m.fail("message format '" + f.name + "' defined twice");
    log_.formats_[f.name] = std::move(f);
  }

  static FieldDef field(const Message& m, const std::string& format_name, std::string_view item) {
    std::string_view type, name;
    if (!split_key(item, type, name)) m.fail("format '" + format_name + "': bad field '" + std::string(item) + "'");
    std::string_view base;
    uint32_t len;
    if (!split_array(type, base, len)) m.fail("format '" + format_name + "': bad type '" + std::string(type) + "'");
    FieldDef fd;
    fd.type = std::string(base);
    fd.name = std::string(name);
    fd.array_len = len;
    fd.offset = 0;
    fd.size = 0;
    const auto bt = builtin(base);
    fd.base = bt ? *bt : BaseType::Nested;
    return fd;
  }

  // 'I' and 'M': the key's type and name, the rest is the value.
  InfoValue info_value(Message& m, const char* what, std::string& name_out) {
    const std::string_view key = m.key();
    std::string_view t, n;
    if (!split_key(key, t, n)) m.fail(std::string(what) + " with a bad key '" + std::string(key) + "'");
    const std::string_view v = m.c.rest();
    name_out = std::string(n);
    return InfoValue{std::string(t), std::vector<uint8_t>(v.begin(), v.end())};
  }

  void info(Message& m) {
    std::string name;
    InfoValue v = info_value(m, "info message", name);
    log_.info_[name] = std::move(v);
  }

  void info_multi(Message& m) {
    m.need(1, "is_continued");
    std::string name;
    InfoValue v = info_value(m, "multi info message", name);
    log_.info_multi_[name].push_back(std::move(v));
  }

  // 'P' and 'Q': an int32_t or float parameter.
  static Parameter read_param(Message& m, std::string& name_out) {
    const std::string_view key = m.key();
    const uint8_t* value = m.c.here();
    const size_t value_len = m.c.left();
    std::string_view type, name;
    if (!split_key(key, type, name)) m.fail("parameter with a bad key '" + std::string(key) + "'");
    Parameter p;
    if (type == "float")
      p.is_float = true;
    else if (type != "int32_t")
      m.fail("parameter " + std::string(name) + " has type " + std::string(type) + " (int32_t or float expected)");
    if (value_len != 4)
      m.fail("parameter " + std::string(name) + " has " + std::to_string(value_len) + " value bytes, 4 expected");
    if (p.is_float)
      p.f = load<float>(value);
    else
      p.i = load<int32_t>(value);
    name_out = std::string(name);
    return p;
  }

  void parameter(Message& m) {
    std::string name;
    const Parameter prm = read_param(m, name);
    if (in_data_)
      log_.param_changes_.push_back({last_ts_, name, prm});
    else
      log_.params_[name] = prm;
  }

  void default_parameter(Message& m) {
    m.need(1, "default types");
    std::string name;
    const Parameter prm = read_param(m, name);
    log_.default_params_[name] = prm;
  }

  void add_logged(Message& m) {
    in_data_ = true;
    const uint8_t multi = *m.need(1, "multi id");
    const uint16_t id = load<uint16_t>(m.need(2, "msg id"));
    const std::string name(m.c.rest());
    const FormatDef* f = resolve(name, m.at, 0);
    Topic t;
    t.name_ = name;
    t.multi_id_ = multi;
    t.msg_id_ = id;
    t.format_ = f;
    flatten(*f, "", 0, t.leaves_, 0);
    bool has_ts = false;
    for (const auto& l : t.leaves_)
      if (l.path == "timestamp" && l.type == BaseType::UInt64) {
        has_ts = true;
        t.ts_offset_ = l.offset;
      }
    if (!has_ts) m.fail("topic " + name + " has no 'uint64_t timestamp' field");
    t.min_size_ = f->size;
    for (auto it = f->fields.rbegin(); it != f->fields.rend() && it->is_padding(); ++it) t.min_size_ = it->offset;
    active_[id] = static_cast<int32_t>(log_.topics_.size());
    log_.topics_.push_back(std::move(t));
  }

  // Resolves a format's field offsets and size, nested formats first. `depth` guards against cycles.
  const FormatDef* resolve(const std::string& name, size_t at, int depth) {
    auto it = log_.formats_.find(name);
    if (it == log_.formats_.end()) fail(at, "unknown message format '" + name + "'");
    FormatDef& f = it->second;
    if (f.size != 0 || f.fields.empty()) return &f;
    if (depth > 16) fail(at, "message format '" + name + "' nests too deeply (a cycle?)");
    uint64_t off = 0;
    for (auto& fd : f.fields) {
      const uint64_t elem =
          fd.base == BaseType::Nested ? resolve(fd.type, at, depth + 1)->size : base_type_size(fd.base);
      fd.offset = static_cast<uint32_t>(off);
      const uint64_t size = elem * (fd.array_len == 0 ? 1 : fd.array_len);
      off += size;
      // A data message holds at most 65535 bytes: a larger format can never be logged.
      if (off > 65535) fail(at, "message format '" + name + "' is larger than any ULog message");
      fd.size = static_cast<uint32_t>(size);
    }
    if (off == 0) fail(at, "message format '" + name + "' has size 0");
    f.size = static_cast<uint32_t>(off);
    return &f;
  }

  // The leaves of a resolved format, with paths such as "q[0]" or "esc[1].esc_rpm".
  void flatten(const FormatDef& f, const std::string& prefix, uint32_t base, std::vector<Leaf>& out, int depth) const {
    for (const auto& fd : f.fields) {
      if (fd.is_padding()) continue;
      const std::string path = prefix + fd.name;
      if (fd.base == BaseType::Nested) {
        const FormatDef& sub = log_.formats_.at(fd.type);
        if (fd.array_len == 0) {
          flatten(sub, path + ".", base + fd.offset, out, depth + 1);
        } else {
          for (uint32_t i = 0; i < fd.array_len; ++i)
            flatten(sub, path + "[" + std::to_string(i) + "].", base + fd.offset + i * sub.size, out, depth + 1);
        }
      } else if (fd.base == BaseType::Char && fd.array_len != 0) {
        out.push_back({path, BaseType::Char, base + fd.offset, fd.array_len});
      } else if (fd.array_len == 0) {
        out.push_back({path, fd.base, base + fd.offset, 0});
      } else {
        const uint32_t es = base_type_size(fd.base);
        for (uint32_t i = 0; i < fd.array_len; ++i)
          out.push_back({path + "[" + std::to_string(i) + "]", fd.base, base + fd.offset + i * es, 0});
      }
    }
  }

  void remove_logged(Message& m) {
    in_data_ = true;
    active_[load<uint16_t>(m.need(2, "msg id"))] = -1;
  }

  void data(Message& m) {
    in_data_ = true;
    const uint16_t id = load<uint16_t>(m.need(2, "msg id"));
    if (active_[id] < 0)
      m.fail("data message for msg id " + std::to_string(id) + ", which no add_logged message declared");
    Topic& t = log_.topics_[static_cast<size_t>(active_[id])];
    // PX4 leaves the trailing padding out of the data (its format still lists it): accept any length
    // that holds every real field, and fill the rest with zeros.
    const uint32_t sz = t.format_->size;
    const size_t have = m.c.left();
    if (have < t.min_size_)
      m.fail("data message for " + t.name_ + " has " + std::to_string(have) + " bytes, its format needs " +
             std::to_string(t.min_size_));
    const size_t take = have < sz ? have : sz;
    const uint8_t* d = m.need(take, "its payload");
    t.data_.insert(t.data_.end(), d, d + take);
    t.data_.resize(t.data_.size() + (sz - take), 0);
    ++t.count_;
    ++log_.data_count_;
    last_ts_ = load<uint64_t>(d + t.ts_offset_);
  }

  // 'L' and 'C' (tagged).
  void logged_string(Message& m) {
    in_data_ = true;
    LoggedString s{};
    const uint8_t lvl = *m.need(1, "log level");
    s.level = lvl >= '0' && lvl <= '7' ? static_cast<uint8_t>(lvl - '0') : lvl;
    if (m.type == 'C') s.tag = load<uint16_t>(m.need(2, "tag"));
    s.timestamp_us = load<uint64_t>(m.need(8, "timestamp"));
    s.text = std::string(m.c.rest());
    log_.strings_.push_back(std::move(s));
  }

  void sync(Message& m) {
    in_data_ = true;
    m.need(8, "sync magic");
    ++log_.sync_count_;
  }

  void dropout(Message& m) {
    in_data_ = true;
    log_.dropouts_.push_back({last_ts_, load<uint16_t>(m.need(2, "duration"))});
  }

  std::span<const uint8_t> bytes_;
  const std::string& source_;
  Log log_;
  std::vector<int32_t> active_ = std::vector<int32_t>(65536, -1);  // msg_id -> index into topics_, -1: none
  std::vector<uint64_t> appended_;
  bool in_data_ = false;
  bool first_ = true;
  uint64_t last_ts_ = 0;
};

Log Log::parse(std::span<const uint8_t> bytes, const std::string& source) { return Parser(bytes, source).run(); }

}  // namespace nnfc::ulog
