// MAVLink FTP (FILE_TRANSFER_PROTOCOL's payload, mavlink.io/en/services/ftp.html), the upload side: one
// session writes one file into a fixed-size upload slot the board provides (no file system, no heap).
// CreateFile and OpenFileWO open the slot for "/NAME.tflite" (the only files there are); WriteFile writes
// at any offset, in any order, again if the ground station resends; TerminateSession closes the file;
// ResetSessions closes everything. The file is complete when every byte from 0 to its end was written.
// Other opcodes are answered UnknownCommand (no downloads, no directories), as the spec lets a server.
// A request with the sequence number of the last one gets the last response again (the spec's resend).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::mavlink::ftp {

// Opcodes and error codes (MAV_FTP_OPCODE, MAV_FTP_ERR in common.xml).
enum Opcode : uint8_t {
  kOpNone = 0,
  kOpTerminateSession = 1,
  kOpResetSessions = 2,
  kOpListDirectory = 3,
  kOpOpenFileRO = 4,
  kOpReadFile = 5,
  kOpCreateFile = 6,
  kOpWriteFile = 7,
  kOpOpenFileWO = 11,
  kOpAck = 128,
  kOpNak = 129,
};
enum Error : uint8_t {
  kErrNone = 0,
  kErrFail = 1,
  kErrFailErrno = 2,
  kErrInvalidDataSize = 3,
  kErrInvalidSession = 4,
  kErrNoSessionsAvailable = 5,
  kErrEof = 6,
  kErrUnknownCommand = 7,
  kErrFileExists = 8,
  kErrFileProtected = 9,
  kErrFileNotFound = 10,
};

inline constexpr size_t kPayloadBytes = 251;  // FILE_TRANSFER_PROTOCOL.payload
inline constexpr size_t kHeaderBytes = 12;    // seq u16, session, opcode, size, req_opcode, burst, pad, offset u32
inline constexpr size_t kMaxData = kPayloadBytes - kHeaderBytes;
inline constexpr size_t kMaxName = 48;
inline constexpr uint8_t kErrnoNoSpace = 28;  // ENOSPC, with FailErrno: the file does not fit the slot

// The payload's fields.
struct Packet {
  uint16_t seq = 0;
  uint8_t session = 0, opcode = 0, size = 0, req_opcode = 0, burst_complete = 0;
  uint32_t offset = 0;
  uint8_t data[kMaxData] = {};
  static Packet decode(const uint8_t p[kPayloadBytes]);
  void encode(uint8_t p[kPayloadBytes]) const;
};

// Where an upload lands: `capacity` bytes (16-byte aligned, as the model loader reads in place) and a
// bitmap of the bytes written, (capacity + 7) / 8 bytes. Both owned by the board; capacity 0: no uploads.
struct UploadSlot {
  uint8_t* data = nullptr;
  size_t capacity = 0;
  uint8_t* written = nullptr;
};

class Server {
 public:
  void set_slot(const UploadSlot& slot);
  // Answers one request (a FILE_TRANSFER_PROTOCOL payload) into `response`.
  void handle(const uint8_t request[kPayloadBytes], uint8_t response[kPayloadBytes]);

  bool session_open() const { return open_; }
  size_t capacity() const { return slot_.capacity; }
  // Whether the ground station was told (once per session) that the file does not fit.
  bool told_no_space() const { return told_no_space_; }
  void set_told_no_space() { told_no_space_ = true; }
  // The last file written and closed, whole: nullptr while a session is open or bytes are missing.
  const uint8_t* file() const { return complete() ? slot_.data : nullptr; }
  size_t file_size() const { return size_; }
  const char* file_name() const { return name_; }
  // Why file() is nullptr ("" if it is not), for the STATUSTEXT of a refused switch.
  const char* missing() const;
  // The slot's bytes now belong to someone else (a policy flies from them): the next upload needs a new slot.
  void release() { size_ = 0, name_[0] = '\0', have_file_ = false; }

 private:
  bool complete() const { return have_file_ && !open_ && covered_ == size_; }
  void nak(Packet& r, Error e, uint8_t errno_value = 0);
  void open_file(const Packet& q, Packet& r, bool truncate);
  void write(const Packet& q, Packet& r);

  UploadSlot slot_;
  bool open_ = false, have_file_ = false, told_no_space_ = false;
  uint8_t session_ = 0;  // id of the open session
  uint8_t next_session_ = 0;
  size_t size_ = 0;     // one past the last byte written
  size_t covered_ = 0;  // distinct bytes written
  char name_[kMaxName] = {};
  bool answered_ = false;  // last_ holds the last response (for a resent request)
  uint16_t last_seq_ = 0;
  uint8_t last_[kPayloadBytes] = {};
};

}  // namespace nnfc::mavlink::ftp
