// The link module on the emulated Cortex-M7 (QEMU mps2-an500): a Link on static storage with a memory
// stream; one second of gyro publishes must send a HEARTBEAT with PX4's identity, a COMMAND_LONG it
// does not know must be answered UNSUPPORTED with a STATUSTEXT, and a parameter list must come back
// whole; with a signing key, every frame is signed with it and an unsigned command is denied. The image's link check
// proves the module pulls in no heap, exceptions or RTTI. Exits 0 or 1.
#include <string.h>

#include "console.h"
#include "modules/mavlink/link.h"

namespace con = nnfc::m7::console;
namespace mav = nnfc::mavlink;

namespace {
int g_failures = 0;
void check(bool ok, const char* what) {
  con::write(ok ? "  ok   " : "  FAIL ");
  con::write(what);
  con::write("\n");
  g_failures += ok ? 0 : 1;
}

struct MemoryStream final : mav::ByteStream {
  uint8_t in[512];
  size_t in_len = 0;
  mav::Parser out;  // parses what the link writes
  int heartbeats = 0, acks_unsupported = 0, acks_denied = 0, texts = 0, params = 0, signed_ok = 0, not_signed_ok = 0;
  bool px4 = false;
  size_t read(uint8_t* buf, size_t cap) override {
    const size_t n = in_len < cap ? in_len : cap;
    memcpy(buf, in, n);
    in_len = 0;
    return n;
  }
  size_t write(const uint8_t* d, size_t n) override {
    out.push(d, n, [this](const mav::Frame& f) {
      if (f.is<mav::msg::Heartbeat>()) {
        ++heartbeats;
        const auto h = f.as<mav::msg::Heartbeat>();
        px4 = h.autopilot == 12 && h.type == 2 && h.custom_mode == (3u << 16);
      }
      if (f.is<mav::msg::CommandAck>()) acks_unsupported += f.as<mav::msg::CommandAck>().result == 3;
      if (f.is<mav::msg::CommandAck>()) acks_denied += f.as<mav::msg::CommandAck>().result == 2;
      if (f.signature_check == mav::SignatureCheck::kValid)
        ++signed_ok;
      else
        ++not_signed_ok;
      if (f.is<mav::msg::Statustext>()) ++texts;
      if (f.is<mav::msg::ParamValue>()) ++params;
    });
    return n;
  }
};

constexpr nnfc::core::ParamDef kTestParams[] = {
    {"TEST_A", nnfc::core::ParamType::Float, 1.f, 0.f, 2.f, "", "a"},
    {"TEST_B", nnfc::core::ParamType::Int32, 3.f, 0.f, 9.f, "", "b"},
};

nnfc::msg::Topics g_topics;
nnfc::core::Params g_params;
nnfc::core::ManualClock g_clock;
nnfc::core::WorkQueue g_queue;
nnfc::core::Airframe g_airframe;
nnfc::core::Context g_ctx{g_topics, g_params, g_clock, g_queue, g_airframe};
MemoryStream g_stream;
mav::Link g_link(g_ctx, g_stream);

void run_ms(int ms) {
  for (int i = 0; i < ms; ++i) {
    g_clock.advance_us(1000);
    nnfc::msg::vehicle_angular_velocity_s w{};
    w.timestamp = g_clock.now_us();
    g_topics.vehicle_angular_velocity.publish(w);
    g_queue.run_pending();
  }
}
}  // namespace

int main() {
  g_airframe.num_motors = 4;
  check(g_params.add(kTestParams) == nnfc::core::ParamResult::Ok, "parameters added");
  check(g_link.init(), "link starts");
  check(g_link.add_mode(0, "position", mav::px4::custom_mode(mav::px4::kMainPosctl)), "mode added");
  run_ms(1100);
  check(g_stream.heartbeats >= 1 && g_stream.px4, "heartbeat with PX4 identity and POSCTL");

  mav::Sender gcs(255, 190);
  mav::msg::CommandLong c;
  c.command = 31000;
  c.target_system = 1;
  g_stream.in_len = gcs.send(c, g_stream.in, sizeof g_stream.in);
  run_ms(2);
  check(g_stream.acks_unsupported == 1 && g_stream.texts >= 1, "unknown command: UNSUPPORTED and STATUSTEXT");

  mav::msg::ParamRequestList r;
  r.target_system = 1;
  g_stream.in_len = gcs.send(r, g_stream.in, sizeof g_stream.in);
  run_ms(3);
  check(g_stream.params == 2, "parameter list");

  uint8_t key[mav::Signing::kKeyLength];
  for (size_t i = 0; i < sizeof key; ++i) key[i] = static_cast<uint8_t>(3 * i + 1);
  mav::Signing verify;
  verify.set_key(key);
  g_stream.out.set_signing(&verify);
  g_link.set_signing_key(key);
  g_stream.signed_ok = g_stream.not_signed_ok = 0;
  run_ms(1100);
  check(g_stream.signed_ok > 10 && g_stream.not_signed_ok == 0, "signing: every frame signed with the key");
  c.command = 400;
  g_stream.in_len = gcs.send(c, g_stream.in, sizeof g_stream.in);
  run_ms(2);
  check(g_stream.acks_denied == 1 && g_link.stats().unsigned_refused == 1, "signing: unsigned command denied");

  con::write(g_failures ? "m7_link_test: FAILED\n" : "m7_link_test: passed\n");
  return g_failures ? 1 : 0;
}
