// PX4 ULog writer (file format version 1) onto a byte sink. Freestanding: no heap, each message is
// assembled in a fixed buffer inside the writer and handed to the sink whole, so a full sink never
// leaves half a message behind; lost data messages are reported in the log as a dropout ('O').
//
// Order the format requires: header(), then definitions (format, info, info_multi, parameter), then the
// data section (add_logged, data, logged_string, sync, dropout, parameter changes).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "ulog_fields.h"

namespace nnfc::logger {

// Where the bytes go: a RAM buffer on the microcontroller, a file on the host.
class ByteSink {
 public:
  // Writes all `size` bytes, or none and returns false (no room).
  virtual bool write(const uint8_t* data, size_t size) = 0;

 protected:
  ~ByteSink() = default;
};

// A sink over caller-owned memory; stops accepting messages when full.
class BufferSink final : public ByteSink {
 public:
  BufferSink(uint8_t* buffer, size_t capacity) : buf_(buffer), cap_(capacity) {}
  bool write(const uint8_t* data, size_t size) override;
  const uint8_t* data() const { return buf_; }
  size_t size() const { return len_; }
  size_t capacity() const { return cap_; }
  void clear() { len_ = 0; }

 private:
  uint8_t* buf_;
  size_t cap_;
  size_t len_ = 0;
};

// ULog log levels, written as the ASCII digit PX4 uses ('0' emergency ... '7' debug).
enum class LogLevel : uint8_t { Emergency = '0', Alert, Critical, Error, Warning, Notice, Info, Debug };

enum class WriteStatus : uint8_t {
  Ok,
  SinkFull,     // message dropped (counted; a dropout message follows once the sink accepts again)
  TooLong,      // message larger than kMaxMessageSize
  OutOfOrder,   // e.g. a format after the data section started, or data before header()
  BadFormat,    // check_format() failed
  BadArgument,  // null pointer, name too long, unknown msg id
};

class UlogWriter {
 public:
  static constexpr size_t kMaxMessageSize = 1024;  // header (3 bytes) + payload
  static constexpr uint8_t kMaxSubscriptions = 32;

  explicit UlogWriter(ByteSink& sink) : sink_(sink) {}

  // File header (magic, version 1, start timestamp in microseconds) followed by the flag-bits message.
  WriteStatus header(uint64_t timestamp_us);

  // Definitions section.
  WriteStatus format(const MessageFormat& f);
  WriteStatus info(const char* name, const char* value);  // char[len] name
  WriteStatus info(const char* name, int32_t value);
  WriteStatus info(const char* name, uint32_t value);
  WriteStatus info(const char* name, float value);
  // A value longer than one message, in pieces: first piece continued=false, following ones true.
  WriteStatus info_multi(const char* name, const char* value, bool continued);
  // In the definitions section: initial values; in the data section: a change during the flight.
  WriteStatus parameter(const char* name, int32_t value);
  WriteStatus parameter(const char* name, float value);

  // Data section. A subscription binds msg_id to a format written earlier.
  WriteStatus add_logged(const MessageFormat& f, uint16_t msg_id, uint8_t multi_id = 0);
  // `msg` points at the struct `f` describes; its first 8 bytes are the timestamp.
  WriteStatus data(uint16_t msg_id, const void* msg);
  WriteStatus logged_string(LogLevel level, uint64_t timestamp_us, const char* text);
  WriteStatus sync();
  WriteStatus dropout(uint16_t duration_ms);

  uint32_t dropped_messages() const { return dropped_; }

 private:
  enum class Section : uint8_t { None, Definitions, Data };
  struct Subscription {
    const MessageFormat* format;
    uint16_t msg_id;
  };

  // Message assembly in buf_: begin() reserves the 3-byte message header, put*() append, finish() sends.
  void begin(uint8_t type);
  void put(const void* data, size_t n);
  void put_u8(uint8_t v) { put(&v, 1); }
  void put_u16(uint16_t v);
  void put_u64(uint64_t v);
  void put_str(const char* s);
  void put_decimal(uint32_t v);                                          // as text, e.g. the 4 of "float[4]"
  void put_key(const char* type, uint32_t array_len, const char* name);  // "type[len] name" with its length byte
  WriteStatus finish(uint64_t timestamp_us = 0, bool is_data = false);
  WriteStatus key_value(uint8_t msg_type, const char* type, uint32_t array_len, const char* name, const void* value,
                        size_t value_size);
  WriteStatus enter_data_section();
  bool find_format(const MessageFormat& f) const;

  ByteSink& sink_;
  Section section_ = Section::None;
  bool overflow_ = false;  // the message being assembled did not fit buf_
  static constexpr size_t kDropoutLen = 5;
  uint8_t buf_[kDropoutLen + kMaxMessageSize];   // room for an owed dropout message in front
  uint8_t* msg() { return buf_ + kDropoutLen; }  // the message being assembled
  UlogWriter(const UlogWriter&) = delete;
  UlogWriter& operator=(const UlogWriter&) = delete;
  size_t len_ = 0;

  const MessageFormat* formats_[kMaxSubscriptions] = {};
  uint8_t format_count_ = 0;
  Subscription subs_[kMaxSubscriptions] = {};
  uint8_t sub_count_ = 0;

  uint32_t dropped_ = 0;
  bool dropping_ = false;  // messages are being lost; a dropout message is owed
  uint64_t drop_start_us_ = 0;
  uint64_t last_data_us_ = 0;
};

}  // namespace nnfc::logger
