#include "modules/mavlink/policy_upload.h"

#include "core/text_builder.h"

namespace nnfc::mavlink {

void PolicyUploadServer::set_target(PolicyTarget* target) {
  target_ = target;
  ftp_.set_slot(target ? target->upload_slot() : ftp::UploadSlot{});
}

void PolicyUploadServer::handle_ftp(const uint8_t request[ftp::kPayloadBytes], uint8_t response[ftp::kPayloadBytes],
                                    uint8_t* severity, char* text, size_t text_size) {
  if (text_size) text[0] = '\0';
  ftp_.handle(request, response);
  const ftp::Packet a = ftp::Packet::decode(response);
  if (a.opcode == ftp::kOpNak && a.data[0] == ftp::kErrFailErrno && a.data[1] == ftp::kErrnoNoSpace &&
      a.req_opcode == ftp::kOpWriteFile && !ftp_.told_no_space()) {
    core::TextBuilder(text, text_size)
        .put("FTP upload refused: the file does not fit the upload slot (")
        .put_uint(ftp_.capacity())
        .put(" bytes)");
    *severity = kMavSeverityWarning;
    ftp_.set_told_no_space();
  }
}

uint8_t PolicyUploadServer::switch_policy(uint8_t* severity, char* text, size_t text_size) {
  core::TextBuilder t(text, text_size);
  *severity = kMavSeverityWarning;
  if (!target_) {
    *severity = kMavSeverityInfo;
    t.put("no policy upload on this board");
    return kMavResultUnsupported;
  }
  t.put("policy switch refused: ");
  const uint8_t* file = ftp_.file();
  if (!file) {
    t.put(ftp_.missing());
    return kMavResultDenied;
  }
  char detail[128];
  if (!target_->switch_policy(file, ftp_.file_size(), ftp_.file_name(), detail, sizeof detail)) {
    t.put(detail);
    return kMavResultDenied;
  }
  ftp_.set_slot(target_->upload_slot());  // the uploaded bytes fly now: the next upload goes elsewhere
  core::TextBuilder(text, text_size).put("policy switched: ").put(detail);
  *severity = kMavSeverityInfo;
  return kMavResultAccepted;
}

}  // namespace nnfc::mavlink
