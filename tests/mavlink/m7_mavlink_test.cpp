// The MAVLink codec on the emulated Cortex-M7 (QEMU mps2-an500): every generated message round-trips
// through encoder and parser, garbage in front of a frame is skipped, a lost frame is counted. The
// image's link check proves the codec pulls in no heap, exceptions or RTTI. Exits 0 or 1.
#include "console.h"
#include "modules/mavlink/parser.h"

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

uint8_t g_out[mav::kMaxFrameLength];
uint8_t g_a[255], g_b[255];

struct RoundTrip {
  mav::Parser& parser;
  int ok = 0;
  uint8_t seq = 0;
  template <class M>
  void operator()() {
    // Distinct nonzero bytes: each field's value is position-dependent, nothing truncates.
    for (int i = 0; i < M::kMaxLength; ++i) g_a[i] = static_cast<uint8_t>(i * 7 + M::kId + 1) | 1;
    const M m = M::unpack(g_a, M::kMaxLength);
    const size_t n = mav::encode(g_out, sizeof g_out, mav::FrameHeader{seq++, 1, 1, 0}, m);
    bool got = false;
    parser.push(g_out, n, [&](const mav::Frame& f) {
      f.as<M>().pack(g_b);
      bool same = f.msgid == M::kId;
      for (int i = 0; i < M::kMaxLength; ++i) same = same && g_a[i] == g_b[i];
      got = same;
    });
    ok += got;
  }
};
}  // namespace

int main() {
  mav::Parser parser;
  RoundTrip rt{parser};
  mav::for_each_message_type(rt);
  check(rt.ok == static_cast<int>(mav::kMessageCount), "every generated message round-trips");
  check(parser.stats().frames_ok == mav::kMessageCount && parser.stats().lost == 0, "frames counted, none lost");

  const uint8_t garbage[] = {0xFD, 0x20, 0x00, 0xFD, 0xFD, 0x13, 0x37};
  int frames = 0;
  parser.push(garbage, sizeof garbage, [&](const mav::Frame&) { ++frames; });
  mav::msg::Heartbeat hb;
  hb.type = 2;
  // Frames 0..kMessageCount-1 came; seq kMessageCount + 1 next: one frame lost.
  const auto next = static_cast<uint8_t>(mav::kMessageCount + 1);
  const size_t n = mav::encode(g_out, sizeof g_out, mav::FrameHeader{next, 1, 1, 0}, hb);
  parser.push(g_out, n, [&](const mav::Frame& f) { frames += f.as<mav::msg::Heartbeat>().type == 2; });
  check(frames == 1, "a frame after garbage is received");
  check(parser.stats().lost == 1, "the gap in the sequence is counted");

  con::write(g_failures ? "m7_mavlink_test: FAILED\n" : "m7_mavlink_test: passed\n");
  return g_failures ? 1 : 0;
}
