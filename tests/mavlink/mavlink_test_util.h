// Helpers of the MAVLink tests: random field values through the generated visit(), and equality by
// packed bytes (exact, floats included).
#pragma once
#include <cstdint>
#include <cstring>
#include <random>
#include <type_traits>
#include <vector>

#include "modules/mavlink/frame.h"
#include "modules/mavlink/parser.h"

namespace nnfc::mavlink::test {

struct Filler {
  std::mt19937_64& rng;
  bool zero = false;
  template <class T>
  void set(T& v) {
    if (zero) {
      v = T{};
    } else if constexpr (std::is_same_v<T, char>) {
      v = static_cast<char>('a' + rng() % 26);
    } else if constexpr (std::is_floating_point_v<T>) {
      v = static_cast<T>(std::uniform_real_distribution<double>(-1000.0, 1000.0)(rng));
    } else {
      v = static_cast<T>(rng());
      if (v == 0) v = 1;  // nonzero, so every field shows up in the packed bytes
    }
  }
  template <class T>
  void operator()(const char*, T& v) {
    set(v);
  }
  template <class T, size_t N>
  void operator()(const char*, T (&v)[N]) {
    for (auto& x : v) set(x);
  }
};

template <class M>
M random_message(std::mt19937_64& rng) {
  M m;
  m.visit(Filler{rng});
  return m;
}

template <class M>
std::vector<uint8_t> packed(const M& m) {
  std::vector<uint8_t> p(M::kMaxLength);
  m.pack(p.data());
  return p;
}

template <class M>
std::vector<uint8_t> frame_bytes(const M& m, FrameHeader h = {}) {
  std::vector<uint8_t> out(kMaxFrameLength);
  out.resize(encode(out.data(), out.size(), h, m));
  return out;
}

// Parses bytes; returns the frames (copied out of the parser's callback).
inline std::vector<Frame> parse_all(Parser& p, const std::vector<uint8_t>& bytes) {
  std::vector<Frame> frames;
  p.push(bytes.data(), bytes.size(), [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

}  // namespace nnfc::mavlink::test
