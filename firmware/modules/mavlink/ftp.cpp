#include "modules/mavlink/ftp.h"

#include <string.h>

namespace nnfc::mavlink::ftp {

Packet Packet::decode(const uint8_t p[kPayloadBytes]) {
  Packet q;
  q.seq = static_cast<uint16_t>(p[0] | p[1] << 8);
  q.session = p[2], q.opcode = p[3], q.size = p[4], q.req_opcode = p[5], q.burst_complete = p[6];
  q.offset = static_cast<uint32_t>(p[8]) | static_cast<uint32_t>(p[9]) << 8 | static_cast<uint32_t>(p[10]) << 16 |
             static_cast<uint32_t>(p[11]) << 24;
  memcpy(q.data, p + kHeaderBytes, kMaxData);
  return q;
}

void Packet::encode(uint8_t p[kPayloadBytes]) const {
  memset(p, 0, kPayloadBytes);
  p[0] = static_cast<uint8_t>(seq), p[1] = static_cast<uint8_t>(seq >> 8);
  p[2] = session, p[3] = opcode, p[4] = size, p[5] = req_opcode, p[6] = burst_complete;
  for (int i = 0; i < 4; ++i) p[8 + i] = static_cast<uint8_t>(offset >> (8 * i));
  memcpy(p + kHeaderBytes, data, size <= kMaxData ? size : kMaxData);
}

void Server::set_slot(const UploadSlot& slot) {
  slot_ = slot.data && slot.written ? slot : UploadSlot{};
  open_ = have_file_ = false;
  size_ = covered_ = 0;
  name_[0] = '\0';
}

const char* Server::missing() const {
  if (open_) return "the upload's FTP session is still open";
  if (!have_file_ || size_ == 0) return "no file uploaded";
  if (covered_ != size_) return "the upload has bytes never written";
  return "";
}

void Server::nak(Packet& r, Error e, uint8_t errno_value) {
  r.opcode = kOpNak;
  r.data[0] = e;
  r.size = 1;
  if (e == kErrFailErrno) r.data[1] = errno_value, r.size = 2;
}

void Server::open_file(const Packet& q, Packet& r, bool truncate) {
  // The path: "/NAME.tflite" or "NAME.tflite", NAME without '/'.
  if (q.size == 0 || q.size > kMaxData) return nak(r, kErrInvalidDataSize);
  char path[kMaxData + 1];
  memcpy(path, q.data, q.size);
  path[q.size] = '\0';
  const char* name = path[0] == '/' ? path + 1 : path;
  const size_t n = strlen(name);
  if (n <= 7 || n >= kMaxName || strchr(name, '/') || strcmp(name + n - 7, ".tflite") != 0)
    return nak(r, kErrFileProtected);  // nothing but policies can be written
  if (!slot_.capacity) return nak(r, kErrFileProtected);
  if (open_) return nak(r, kErrNoSessionsAvailable);
  if (!truncate && !(have_file_ && strcmp(name, name_) == 0)) return nak(r, kErrFileNotFound);
  if (truncate || !have_file_) {
    memset(slot_.written, 0, (slot_.capacity + 7) / 8);
    size_ = covered_ = 0;
  }
  memcpy(name_, name, n + 1);
  have_file_ = true;
  open_ = true;
  told_no_space_ = false;
  session_ = next_session_++;
  r.session = session_;
}

void Server::write(const Packet& q, Packet& r) {
  if (!open_ || q.session != session_) return nak(r, kErrInvalidSession);
  if (q.size > kMaxData) return nak(r, kErrInvalidDataSize);
  if (static_cast<uint64_t>(q.offset) + q.size > slot_.capacity) return nak(r, kErrFailErrno, kErrnoNoSpace);
  for (size_t i = 0; i < q.size; ++i) {
    const size_t at = q.offset + i;
    const uint8_t bit = static_cast<uint8_t>(1u << (at % 8));
    if (!(slot_.written[at / 8] & bit)) slot_.written[at / 8] |= bit, ++covered_;
    slot_.data[at] = q.data[i];
  }
  if (q.offset + q.size > size_) size_ = q.offset + q.size;
  r.offset = q.offset;
}

void Server::handle(const uint8_t request[kPayloadBytes], uint8_t response[kPayloadBytes]) {
  const Packet q = Packet::decode(request);
  if (answered_ && q.seq == last_seq_) {  // a resend: the same answer, nothing done twice
    memcpy(response, last_, kPayloadBytes);
    return;
  }
  Packet r;
  r.seq = static_cast<uint16_t>(q.seq + 1);
  r.session = q.session;
  r.opcode = kOpAck;
  r.req_opcode = q.opcode;
  switch (q.opcode) {
    case kOpNone:
      break;
    case kOpCreateFile:
      open_file(q, r, true);
      break;
    case kOpOpenFileWO:
      open_file(q, r, false);
      break;
    case kOpWriteFile:
      write(q, r);
      break;
    case kOpTerminateSession:
      if (!open_ || q.session != session_)
        nak(r, kErrInvalidSession);
      else
        open_ = false;
      break;
    case kOpResetSessions:
      open_ = false;
      break;
    default:
      nak(r, kErrUnknownCommand);
      break;
  }
  r.encode(response);
  memcpy(last_, response, kPayloadBytes);
  last_seq_ = q.seq;
  answered_ = true;
}

}  // namespace nnfc::mavlink::ftp
