#include "ulog_writer.h"

#include <string.h>

#include "core/text_builder.h"

namespace nnfc::logger {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "ULog is little endian; structs are logged as they are");

namespace {
constexpr uint8_t kMagic[8] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 0x01};  // magic + version 1
constexpr uint8_t kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr size_t kHeaderLen = 3;  // uint16 msg_size + uint8 msg_type

}  // namespace

bool BufferSink::write(const uint8_t* data, size_t size) {
  if (size > cap_ - len_) return false;
  memcpy(buf_ + len_, data, size);
  len_ += size;
  return true;
}

void UlogWriter::begin(uint8_t type) {
  overflow_ = false;
  msg()[2] = type;
  len_ = kHeaderLen;
}

void UlogWriter::put(const void* data, size_t n) {
  if (overflow_ || n > kMaxMessageSize - len_) {
    overflow_ = true;
    return;
  }
  memcpy(msg() + len_, data, n);
  len_ += n;
}

void UlogWriter::put_u16(uint16_t v) {
  const uint8_t b[2] = {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8)};
  put(b, 2);
}

void UlogWriter::put_u64(uint64_t v) {
  uint8_t b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
  put(b, 8);
}

void UlogWriter::put_str(const char* s) { put(s, strlen(s)); }

void UlogWriter::put_decimal(uint32_t v) {
  char digits[11];
  core::TextBuilder t(digits, sizeof digits);
  t.put_uint(v);
  put(digits, t.length());
}

void UlogWriter::put_key(const char* type, uint32_t array_len, const char* name) {
  const size_t len_pos = len_;
  put_u8(0);
  put_str(type);
  if (array_len != 0) {
    put_u8('[');
    put_decimal(array_len);
    put_u8(']');
  }
  put_u8(' ');
  put_str(name);
  const size_t key_len = len_ - len_pos - 1;
  if (key_len > 255) overflow_ = true;  // the key length is one byte
  if (!overflow_) msg()[len_pos] = static_cast<uint8_t>(key_len);
}

WriteStatus UlogWriter::finish(uint64_t timestamp_us, bool is_data) {
  if (overflow_) return WriteStatus::TooLong;
  const size_t payload = len_ - kHeaderLen;
  msg()[0] = static_cast<uint8_t>(payload);
  msg()[1] = static_cast<uint8_t>(payload >> 8);
  const uint8_t* out = msg();
  size_t out_len = len_;
  if (is_data && dropping_) {
    // A dropout is owed: it goes in front of this message, in the same write, so the gap is logged
    // exactly once and only together with the data that ends it.
    const uint64_t gap_ms = timestamp_us > drop_start_us_ ? (timestamp_us - drop_start_us_) / 1000 : 0;
    const uint16_t ms = static_cast<uint16_t>(gap_ms > 0xFFFF ? 0xFFFF : (gap_ms == 0 ? 1 : gap_ms));
    const uint8_t o[kDropoutLen] = {2, 0, 'O', static_cast<uint8_t>(ms), static_cast<uint8_t>(ms >> 8)};
    memcpy(buf_, o, kDropoutLen);
    out = buf_;
    out_len += kDropoutLen;
  }
  if (!sink_.write(out, out_len)) {
    if (is_data) {
      ++dropped_;
      if (!dropping_) {
        dropping_ = true;
        drop_start_us_ = timestamp_us != 0 ? timestamp_us : last_data_us_;
      }
    }
    return WriteStatus::SinkFull;
  }
  if (is_data) dropping_ = false;
  if (is_data && timestamp_us != 0) last_data_us_ = timestamp_us;
  return WriteStatus::Ok;
}

WriteStatus UlogWriter::header(uint64_t timestamp_us) {
  if (section_ != Section::None) return WriteStatus::OutOfOrder;
  uint8_t h[16];
  memcpy(h, kMagic, 8);
  for (int i = 0; i < 8; ++i) h[8 + i] = static_cast<uint8_t>(timestamp_us >> (8 * i));
  if (!sink_.write(h, sizeof(h))) return WriteStatus::SinkFull;
  // Flag bits: no compatible or incompatible flags, no appended data.
  begin('B');
  const uint8_t zeros[8] = {};
  put(zeros, 8);                           // compat_flags
  put(zeros, 8);                           // incompat_flags
  for (int i = 0; i < 3; ++i) put_u64(0);  // appended_offsets
  const WriteStatus s = finish();
  if (s == WriteStatus::Ok) section_ = Section::Definitions;
  return s;
}

WriteStatus UlogWriter::format(const MessageFormat& f) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  if (check_format(f) != FormatError::None) return WriteStatus::BadFormat;
  if (find_format(f)) return WriteStatus::Ok;  // already written
  if (format_count_ == kMaxSubscriptions) return WriteStatus::BadArgument;
  begin('F');
  put_str(f.name);
  put_u8(':');
  uint32_t cursor = 0;
  uint32_t pad_index = 0;
  for (uint16_t i = 0; i < f.field_count; ++i) {
    const Field& fd = f.fields[i];
    if (fd.offset > cursor) {  // a hole the compiler left for alignment
      put_str("uint8_t[");
      put_decimal(fd.offset - cursor);
      put_str("] _padding");
      put_decimal(pad_index++);
      put_u8(';');
    }
    put_str(ulog_type_name(fd.type));
    if (fd.count > 1) {
      put_u8('[');
      put_decimal(fd.count);
      put_u8(']');
    }
    put_u8(' ');
    put_str(fd.name);
    put_u8(';');
    cursor = fd.offset + fd.size();
  }
  const WriteStatus s = finish();
  if (s == WriteStatus::Ok) formats_[format_count_++] = &f;
  return s;
}

WriteStatus UlogWriter::key_value(uint8_t msg_type, const char* type, uint32_t array_len, const char* name,
                                  const void* value, size_t value_size) {
  if (name == nullptr || value == nullptr) return WriteStatus::BadArgument;
  begin(msg_type);
  put_key(type, array_len, name);
  put(value, value_size);
  return finish();
}

WriteStatus UlogWriter::info(const char* name, const char* value) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  if (value == nullptr) return WriteStatus::BadArgument;
  const size_t n = strlen(value);
  return key_value('I', "char", static_cast<uint32_t>(n), name, value, n);
}

WriteStatus UlogWriter::info(const char* name, int32_t value) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  return key_value('I', "int32_t", 0, name, &value, 4);
}

WriteStatus UlogWriter::info(const char* name, uint32_t value) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  return key_value('I', "uint32_t", 0, name, &value, 4);
}

WriteStatus UlogWriter::info(const char* name, float value) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  return key_value('I', "float", 0, name, &value, 4);
}

WriteStatus UlogWriter::info_multi(const char* name, const char* value, bool continued) {
  if (section_ != Section::Definitions) return WriteStatus::OutOfOrder;
  if (name == nullptr || value == nullptr) return WriteStatus::BadArgument;
  const size_t n = strlen(value);
  begin('M');
  put_u8(continued ? 1 : 0);
  put_key("char", static_cast<uint32_t>(n), name);
  put(value, n);
  return finish();
}

WriteStatus UlogWriter::parameter(const char* name, int32_t value) {
  if (section_ == Section::None) return WriteStatus::OutOfOrder;
  return key_value('P', "int32_t", 0, name, &value, 4);
}

WriteStatus UlogWriter::parameter(const char* name, float value) {
  if (section_ == Section::None) return WriteStatus::OutOfOrder;
  return key_value('P', "float", 0, name, &value, 4);
}

WriteStatus UlogWriter::enter_data_section() {
  if (section_ == Section::None) return WriteStatus::OutOfOrder;
  section_ = Section::Data;
  return WriteStatus::Ok;
}

bool UlogWriter::find_format(const MessageFormat& f) const {
  for (uint8_t i = 0; i < format_count_; ++i)
    if (formats_[i] == &f || detail::str_eq(formats_[i]->name, f.name)) return true;
  return false;
}

WriteStatus UlogWriter::add_logged(const MessageFormat& f, uint16_t msg_id, uint8_t multi_id) {
  if (!find_format(f)) return WriteStatus::OutOfOrder;  // format() must come first
  if (enter_data_section() != WriteStatus::Ok) return WriteStatus::OutOfOrder;
  if (sub_count_ == kMaxSubscriptions) return WriteStatus::BadArgument;
  for (uint8_t i = 0; i < sub_count_; ++i)
    if (subs_[i].msg_id == msg_id) return WriteStatus::BadArgument;
  begin('A');
  put_u8(multi_id);
  put_u16(msg_id);
  put_str(f.name);
  const WriteStatus s = finish();
  if (s == WriteStatus::Ok) subs_[sub_count_++] = {&f, msg_id};
  return s;
}

WriteStatus UlogWriter::data(uint16_t msg_id, const void* msg) {
  if (section_ != Section::Data) return WriteStatus::OutOfOrder;
  if (msg == nullptr) return WriteStatus::BadArgument;
  const MessageFormat* f = nullptr;
  for (uint8_t i = 0; i < sub_count_; ++i)
    if (subs_[i].msg_id == msg_id) f = subs_[i].format;
  if (f == nullptr) return WriteStatus::BadArgument;
  uint64_t timestamp;
  memcpy(&timestamp, msg, sizeof(timestamp));
  begin('D');
  put_u16(msg_id);
  put(msg, logged_size(*f));
  return finish(timestamp, true);
}

WriteStatus UlogWriter::logged_string(LogLevel level, uint64_t timestamp_us, const char* text) {
  if (enter_data_section() != WriteStatus::Ok) return WriteStatus::OutOfOrder;
  if (text == nullptr) return WriteStatus::BadArgument;
  begin('L');
  put_u8(static_cast<uint8_t>(level));
  put_u64(timestamp_us);
  put_str(text);
  return finish(timestamp_us, true);
}

WriteStatus UlogWriter::sync() {
  if (enter_data_section() != WriteStatus::Ok) return WriteStatus::OutOfOrder;
  begin('S');
  put(kSyncMagic, 8);
  return finish();
}

WriteStatus UlogWriter::dropout(uint16_t duration_ms) {
  if (enter_data_section() != WriteStatus::Ok) return WriteStatus::OutOfOrder;
  begin('O');
  put_u16(duration_ms);
  return finish();
}

}  // namespace nnfc::logger
