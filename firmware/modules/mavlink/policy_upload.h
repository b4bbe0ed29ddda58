// A new policy over MAVLink without a restart (issue 14 item 5), the part both boards' links share: the
// link module (link.h: `nnfc sitl`, UDP) and the HIL module (hil.h: `nnfc fly --hitl`, the Cortex-M7
// image's UART) serve the same FILE_TRANSFER_PROTOCOL uploads (ftp.h) into the board's upload slot and
// the same MAV_CMD_USER_1 (31010) that verifies the uploaded file and switches the neural mode to it.
// What each answer says (the COMMAND_ACK result and the STATUSTEXT) is decided here; the caller sends it.
// Freestanding, heap-free.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modules/mavlink/ftp.h"
#include "modules/mavlink/messages.h"  // enums:: (generated)

namespace nnfc::mavlink {

// The board's end (link_policy.h wires it to the neural module).
class PolicyTarget {
 public:
  // Where the next upload goes (never the bytes a policy flies from); capacity 0: no uploads.
  virtual ftp::UploadSlot upload_slot() = 0;
  // Verifies the uploaded file and makes the neural mode fly it. False, with `why`, when refused: the
  // policy flying now stays.
  virtual bool switch_policy(const uint8_t* data, size_t size, const char* name, char* why, size_t why_size) = 0;

 protected:
  ~PolicyTarget() = default;
};

inline constexpr uint16_t kCmdSwitchPolicy = enums::mav_cmd::kUser1;
inline constexpr uint8_t kMavResultAccepted = enums::mav_result::kAccepted,
                         kMavResultDenied = enums::mav_result::kDenied,
                         kMavResultUnsupported = enums::mav_result::kUnsupported;
inline constexpr uint8_t kMavSeverityWarning = enums::mav_severity::kWarning,
                         kMavSeverityInfo = enums::mav_severity::kInfo;

class PolicyUploadServer {
 public:
  void set_target(PolicyTarget* target);
  bool enabled() const { return target_ != nullptr; }
  const ftp::Server& ftp() const { return ftp_; }

  // Answers one FTP request into `response`. When the ground station must also be told something (the
  // file does not fit the slot: once per session), *severity and `text` say it; else text is "".
  void handle_ftp(const uint8_t request[ftp::kPayloadBytes], uint8_t response[ftp::kPayloadBytes], uint8_t* severity,
                  char* text, size_t text_size);
  // MAV_CMD_USER_1: verifies the uploaded file and switches. The MAV_RESULT, with `text` (the
  // STATUSTEXT: why it was refused, or which policy flies now) and its *severity.
  uint8_t switch_policy(uint8_t* severity, char* text, size_t text_size);

 private:
  PolicyTarget* target_ = nullptr;
  ftp::Server ftp_;
};

}  // namespace nnfc::mavlink
