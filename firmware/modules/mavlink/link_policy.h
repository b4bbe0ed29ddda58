// Board wiring of policy uploads (policy_upload.h's PolicyTarget, served by link.h and hil.h) to the neural module: two
// fixed-size upload slots of N bytes (a policy flies from one, read in place, while the next upload fills the other),
// verified and switched by NeuralControl::switch_model (the model loader's checks: 15 -> 4 float I/O or
// what the metadata declares, operators the engine runs, the arena fits; a file too big never gets in,
// FTP refuses it). Each switch is written to the ULog (when a logger is given) with the file's SHA-256
// and its nnfc metadata, so the log says which policy flew from then on.
// Heap-free; the board chooses N (kHostPolicyUploadBytes on the host; on the Cortex-M7 the HITL image on
// mps2-an500 has 2 x 64 KiB, NNFC_M7_POLICY_UPLOAD_BYTES; the STM32H743 flight image opens no policy at run
// time, see neural_control.h, so it has no slot).
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "core/sha256.h"
#include "core/text_builder.h"
#include "modules/logger/logger.h"
#include "modules/mavlink/policy_upload.h"
#include "modules/neural_control/neural_control.h"
#include "modules/neural_control/policy_model.h"

namespace nnfc::mavlink {

inline constexpr size_t kHostPolicyUploadBytes = 256 * 1024;  // 17x nnfc's 15 KB policies

// "sha256 HEX" of a digest into t (hex_chars of its 64).
inline void put_sha256(core::TextBuilder& t, const uint8_t digest[core::Sha256::kDigestBytes], int hex_chars = 64) {
  static constexpr char kHex[] = "0123456789abcdef";
  t.put("sha256 ");
  for (int i = 0; i < hex_chars && i < 64; ++i) t.put(kHex[(digest[i / 2] >> (i % 2 ? 0 : 4)) & 0xF]);
}

template <size_t N>
class NeuralPolicyUpload final : public PolicyTarget {
 public:
  NeuralPolicyUpload(neural_control::NeuralControl& neural, logger::Logger* log) : neural_(neural), log_(log) {}

  ftp::UploadSlot upload_slot() override { return {slots_[flying_ == 0 ? 1 : 0], N, written_}; }

  bool switch_policy(const uint8_t* data, size_t size, const char* name, char* why, size_t why_size) override {
    nn::Error e;
    if (!neural_.switch_model(data, size, &e)) {
      core::TextBuilder(why, why_size).put(name).put(": ").put(e.message);
      if (log_) {
        char text[200];
        core::TextBuilder(text, sizeof text)
            .put("[neural] uploaded policy ")
            .put(name)
            .put(" refused: ")
            .put(e.message);
        log_->log_string(logger::LogLevel::Warning, text);
      }
      return false;
    }
    flying_ = data == slots_[0] ? 0 : 1;
    uint8_t digest[core::Sha256::kDigestBytes];  // once, for the STATUSTEXT and the log (the file's bytes are many)
    core::Sha256::hash(data, size, digest);
    core::TextBuilder w(why, why_size);
    w.put(name).put(", ");
    put_sha256(w, digest, 16);
    if (log_) log_policy(*log_, neural_, data, size, name, digest);
    return true;
  }

  // "[neural] policy NAME: sha256 HEX, N bytes, metadata JSON" (the metadata cut to fit the line).
  // `digest`: the file's SHA-256 when the caller has it (else computed here).
  static void log_policy(logger::Logger& log, const neural_control::NeuralControl& neural, const uint8_t* data,
                         size_t size, const char* name, const uint8_t* digest = nullptr) {
    uint8_t d[core::Sha256::kDigestBytes];
    if (!digest) core::Sha256::hash(data, size, d), digest = d;
    char text[320];
    core::TextBuilder t(text, sizeof text);
    t.put("[neural] policy ").put(name).put(": ");
    put_sha256(t, digest);
    t.put(", ").put_uint(size).put(" bytes, metadata ");
    const nn::ModelBase& m = neural.model();
    bool found = false;
    for (size_t i = 0; i < m.num_metadata() && !found; ++i) {
      const nn::MetadataInfo md = m.metadata(i);
      if (strcmp(md.name, neural_control::kPolicyMetadataName) != 0) continue;
      t.put(reinterpret_cast<const char*>(md.data), md.size);
      found = true;
    }
    if (!found) t.put("none");
    log.log_string(logger::LogLevel::Info, text);
  }

 private:
  neural_control::NeuralControl& neural_;
  logger::Logger* log_;
  alignas(16) uint8_t slots_[2][N];
  uint8_t written_[(N + 7) / 8];
  int flying_ = -1;  // slot the neural mode flies from; -1: neither (the policy the board started with)
};

}  // namespace nnfc::mavlink
