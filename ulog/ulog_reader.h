// Reads a PX4 ULog file (version 1) into memory: header, formats, info, parameters, subscriptions, data,
// logged strings, dropouts. Nested formats are flattened into leaf fields with paths such as "q[0]" or
// "esc[1].esc_rpm". Bad input throws std::runtime_error naming the file, the byte offset and the problem.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace nnfc::ulog {

enum class BaseType : uint8_t {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float,
  Double,
  Bool,
  Char,
  Nested
};

// Size in bytes of a builtin type (0 for Nested).
uint32_t base_type_size(BaseType t);

struct FieldDef {
  std::string type;  // as written: "float", "uint8_t", or a nested format's name
  std::string name;
  BaseType base;
  uint32_t array_len;  // 0: scalar
  uint32_t offset;     // in the message payload
  uint32_t size;       // total bytes (all elements)
  bool is_padding() const { return name.rfind("_padding", 0) == 0; }
};

struct FormatDef {
  std::string name;
  std::vector<FieldDef> fields;
  uint32_t size = 0;  // payload bytes
};

// One scalar value inside a message: a path and where it sits. char arrays are one leaf (a string).
struct Leaf {
  std::string path;
  BaseType type;
  uint32_t offset;
  uint32_t string_len = 0;  // char[N] leaves: N
};

struct Parameter {
  bool is_float = false;
  int32_t i = 0;
  float f = 0;
  double value() const { return is_float ? static_cast<double>(f) : static_cast<double>(i); }
};

struct ParameterChange {        // a 'P' message in the data section
  uint64_t after_timestamp_us;  // timestamp of the last data message before it
  std::string name;
  Parameter value;
};

struct LoggedString {
  uint8_t level;                // 0 emergency ... 7 debug (the file holds the ASCII digit)
  std::optional<uint16_t> tag;  // tagged strings ('C') only
  uint64_t timestamp_us;
  std::string text;
};

struct Dropout {
  uint64_t after_timestamp_us;
  uint16_t duration_ms;
};

// Info ('I') and multi-info ('M') values keep their declared type and raw bytes.
struct InfoValue {
  std::string type;  // e.g. "char[40]", "int32_t"
  std::vector<uint8_t> bytes;
  std::string as_string() const;  // char arrays: the text; other types: throws
  int64_t as_int() const;         // integer types: the value; other types: throws
  double as_double() const;       // any numeric type
};

class Topic {
 public:
  const std::string& name() const { return name_; }
  uint8_t multi_id() const { return multi_id_; }
  uint16_t msg_id() const { return msg_id_; }
  const FormatDef& format() const { return *format_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  std::span<const uint8_t> raw(size_t i) const { return {data_.data() + i * format_->size, format_->size}; }
  uint64_t timestamp_us(size_t i) const;
  const Leaf& leaf(std::string_view path) const;  // throws if the topic has no such field
  bool has(std::string_view path) const;
  double value(size_t i, const Leaf& leaf) const;              // numeric leaves
  std::string string_value(size_t i, const Leaf& leaf) const;  // char[N] leaves (trailing NULs dropped)
  std::vector<double> series(std::string_view path) const;
  std::vector<double> times_s() const;  // timestamps in seconds

 private:
  friend class Log;
  std::string name_;
  uint8_t multi_id_ = 0;
  uint16_t msg_id_ = 0;
  const FormatDef* format_ = nullptr;
  uint32_t ts_offset_ = 0;
  uint32_t min_size_ = 0;  // payload bytes up to the end of the last non-padding field
  std::vector<Leaf> leaves_;
  std::vector<uint8_t> data_;  // count_ payloads of format_->size bytes, in file order
  size_t count_ = 0;
};

class Log {
 public:
  Log() = default;
  Log(const Log&) = delete;  // topics point into formats_
  Log& operator=(const Log&) = delete;
  Log(Log&&) = default;
  Log& operator=(Log&&) = default;

  static Log read_file(const std::string& path);
  // `source` names the bytes in error messages.
  static Log parse(std::span<const uint8_t> bytes, const std::string& source);

  uint8_t version() const { return version_; }
  uint64_t start_timestamp_us() const { return start_us_; }
  const std::array<uint8_t, 8>& compat_flags() const { return compat_; }
  const std::array<uint8_t, 8>& incompat_flags() const { return incompat_; }

  const std::map<std::string, FormatDef>& formats() const { return formats_; }
  const std::map<std::string, InfoValue>& info() const { return info_; }
  // Multi-info: all pieces per key name, in file order.
  const std::map<std::string, std::vector<InfoValue>>& info_multi() const { return info_multi_; }
  const std::map<std::string, Parameter>& parameters() const { return params_; }  // initial values
  const std::map<std::string, Parameter>& default_parameters() const { return default_params_; }
  const std::vector<ParameterChange>& parameter_changes() const { return param_changes_; }

  // One per add_logged message, in file order.
  const std::vector<Topic>& topics() const { return topics_; }
  const Topic* find(std::string_view name, uint8_t multi_id = 0) const;
  const Topic& topic(std::string_view name, uint8_t multi_id = 0) const;  // throws if absent

  const std::vector<LoggedString>& logged_strings() const { return strings_; }
  const std::vector<Dropout>& dropouts() const { return dropouts_; }
  size_t data_message_count() const { return data_count_; }
  size_t sync_count() const { return sync_count_; }
  size_t unknown_message_count() const { return unknown_count_; }
  bool truncated() const { return truncated_; }  // the file ended inside a message (a log cut off)

 private:
  class Parser;  // parse()'s pieces (ulog_reader.cpp)

  std::string source_;
  uint8_t version_ = 0;
  uint64_t start_us_ = 0;
  std::array<uint8_t, 8> compat_{};
  std::array<uint8_t, 8> incompat_{};
  std::map<std::string, FormatDef> formats_;
  std::map<std::string, InfoValue> info_;
  std::map<std::string, std::vector<InfoValue>> info_multi_;
  std::map<std::string, Parameter> params_;
  std::map<std::string, Parameter> default_params_;
  std::vector<ParameterChange> param_changes_;
  std::vector<Topic> topics_;
  std::vector<LoggedString> strings_;
  std::vector<Dropout> dropouts_;
  size_t data_count_ = 0;
  size_t sync_count_ = 0;
  size_t unknown_count_ = 0;
  bool truncated_ = false;
};

}  // namespace nnfc::ulog
