// Little-endian field access for MAVLink payloads, byte by byte: independent of the host's byte order
// and of alignment (fields sit at any offset of a received buffer).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::mavlink::wire {

template <class U>
inline void put_le(uint8_t* p, U v) {
  for (size_t i = 0; i < sizeof(U); ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
template <class U>
inline U get_le(const uint8_t* p) {
  U v = 0;
  for (size_t i = 0; i < sizeof(U); ++i) v = static_cast<U>(v | static_cast<U>(static_cast<U>(p[i]) << (8 * i)));
  return v;
}

inline void put(uint8_t* p, uint8_t v) { p[0] = v; }
inline void put(uint8_t* p, int8_t v) { p[0] = static_cast<uint8_t>(v); }
inline void put(uint8_t* p, char v) { p[0] = static_cast<uint8_t>(v); }
inline void put(uint8_t* p, uint16_t v) { put_le(p, v); }
inline void put(uint8_t* p, int16_t v) { put_le(p, static_cast<uint16_t>(v)); }
inline void put(uint8_t* p, uint32_t v) { put_le(p, v); }
inline void put(uint8_t* p, int32_t v) { put_le(p, static_cast<uint32_t>(v)); }
inline void put(uint8_t* p, uint64_t v) { put_le(p, v); }
inline void put(uint8_t* p, int64_t v) { put_le(p, static_cast<uint64_t>(v)); }
inline void put(uint8_t* p, float v) { put_le(p, __builtin_bit_cast(uint32_t, v)); }
inline void put(uint8_t* p, double v) { put_le(p, __builtin_bit_cast(uint64_t, v)); }

inline void get(const uint8_t* p, uint8_t& v) { v = p[0]; }
inline void get(const uint8_t* p, int8_t& v) { v = static_cast<int8_t>(p[0]); }
inline void get(const uint8_t* p, char& v) { v = static_cast<char>(p[0]); }
inline void get(const uint8_t* p, uint16_t& v) { v = get_le<uint16_t>(p); }
inline void get(const uint8_t* p, int16_t& v) { v = static_cast<int16_t>(get_le<uint16_t>(p)); }
inline void get(const uint8_t* p, uint32_t& v) { v = get_le<uint32_t>(p); }
inline void get(const uint8_t* p, int32_t& v) { v = static_cast<int32_t>(get_le<uint32_t>(p)); }
inline void get(const uint8_t* p, uint64_t& v) { v = get_le<uint64_t>(p); }
inline void get(const uint8_t* p, int64_t& v) { v = static_cast<int64_t>(get_le<uint64_t>(p)); }
inline void get(const uint8_t* p, float& v) { v = __builtin_bit_cast(float, get_le<uint32_t>(p)); }
inline void get(const uint8_t* p, double& v) { v = __builtin_bit_cast(double, get_le<uint64_t>(p)); }

}  // namespace nnfc::mavlink::wire
