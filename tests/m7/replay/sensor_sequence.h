// A SITL flight's inputs to the firmware, as a compact binary file (tests/m7/data/*.nnfcseq): what the
// SITL board published into the flight stack at each step where it published anything (IMU sample,
// external pose estimate, vehicle command), plus the parameters the flight set. Replaying it into the
// same firmware reproduces that flight's motor commands (open loop: no simulator needed).
// Little-endian, version 1:
//   "NNFCSEQ1", u64 t0_us (time of the first record), u16 num_params, u32 num_records,
//   num_params x {char name[16] (NUL-padded), f32 value},
//   num_records x {u8 flags (1 imu, 2 odometry, 4 command), u16 dt_us (since the previous record; the
//     first: 0),
//     imu:      u16 age_us (timestamp - timestamp_sample), f32 accel[3] (m/s^2, FRD), f32 gyro[3] (rad/s),
//     odometry: u16 age_us, f32 position[3] (NED), f32 velocity[3], f32 q[4] (w x y z),
//     command:  u16 command, f32 param1, param2, param7 (params 3-6 are NaN)}.
// A command in a record is published after that step's sensor data has been processed (as Sitl::command
// does after a step). Freestanding C++17 (the M7 image and the host both read it).
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

namespace nnfc::m7_replay {

inline constexpr char kMagic[8] = {'N', 'N', 'F', 'C', 'S', 'E', 'Q', '1'};
inline constexpr size_t kHeaderBytes = 8 + 8 + 2 + 4;
inline constexpr size_t kParamBytes = 16 + 4;
inline constexpr size_t kParamNameBytes = 16;
enum : uint8_t { kImu = 1, kOdometry = 2, kCommand = 4 };

struct Record {
  uint8_t flags = 0;
  uint64_t time_us = 0;
  uint32_t imu_age_us = 0, odometry_age_us = 0;
  float accel[3] = {}, gyro[3] = {};
  float position[3] = {}, velocity[3] = {}, q[4] = {};
  uint32_t command = 0;
  float param1 = 0, param2 = 0, param7 = 0;
};

// Sequential reader; every read is bounds-checked (a truncated or malformed file gives ok() == false and
// why() says what, never a read past the end).
class SequenceReader {
 public:
  SequenceReader(const uint8_t* data, size_t size) : p_(data), n_(size) {
    if (n_ < kHeaderBytes || memcmp(p_, kMagic, 8) != 0) {
      fail("not a sensor sequence (magic NNFCSEQ1 missing or file too short)");
      return;
    }
    pos_ = 8;
    time_ = u64();
    num_params_ = u16();
    num_records_ = u32();
    params_at_ = pos_;
    if (uint64_t(num_params_) * kParamBytes > n_ - pos_) fail("parameter table past the end of the file");
    pos_ += size_t(num_params_) * kParamBytes;
  }
  bool ok() const { return why_ == nullptr; }
  const char* why() const { return why_; }
  uint32_t num_records() const { return num_records_; }
  uint32_t records_read() const { return read_; }
  uint16_t num_params() const { return num_params_; }
  // Parameter i (i < num_params()): name (NUL-terminated copy into `name`, >= 17 bytes) and value.
  void param(uint16_t i, char* name, float* value) const {
    const uint8_t* p = p_ + params_at_ + size_t(i) * kParamBytes;
    memcpy(name, p, kParamNameBytes);
    name[kParamNameBytes] = '\0';
    memcpy(value, p + kParamNameBytes, 4);
  }
  // The next record; false at the end or on a malformed record (then ok() is false).
  bool next(Record* r) {
    if (!ok() || read_ >= num_records_) return false;
    *r = Record{};
    r->flags = u8();
    const uint16_t dt = u16();
    if (read_ > 0) time_ += dt;
    r->time_us = time_;
    if (r->flags & ~uint8_t(kImu | kOdometry | kCommand)) fail("record with unknown flags");
    if (r->flags & kImu) {
      r->imu_age_us = u16();
      f32s(r->accel, 3);
      f32s(r->gyro, 3);
    }
    if (r->flags & kOdometry) {
      r->odometry_age_us = u16();
      f32s(r->position, 3);
      f32s(r->velocity, 3);
      f32s(r->q, 4);
    }
    if (r->flags & kCommand) {
      r->command = u16();
      r->param1 = f32();
      r->param2 = f32();
      r->param7 = f32();
    }
    if (!ok()) return false;
    ++read_;
    return true;
  }
  // True when every record was read and nothing follows them.
  bool at_clean_end() const { return ok() && read_ == num_records_ && pos_ == n_; }

 private:
  void fail(const char* why) {
    if (!why_) why_ = why;
  }
  bool take(void* out, size_t k) {
    if (!ok() || k > n_ - pos_) {
      fail("record past the end of the file (truncated)");
      memset(out, 0, k);
      return false;
    }
    memcpy(out, p_ + pos_, k);
    pos_ += k;
    return true;
  }
  uint8_t u8() {
    uint8_t v = 0;
    take(&v, 1);
    return v;
  }
  uint16_t u16() {
    uint16_t v = 0;
    take(&v, 2);
    return v;
  }
  uint32_t u32() {
    uint32_t v = 0;
    take(&v, 4);
    return v;
  }
  uint64_t u64() {
    uint64_t v = 0;
    take(&v, 8);
    return v;
  }
  float f32() {
    float v = 0;
    take(&v, 4);
    return v;
  }
  void f32s(float* v, int k) {
    for (int i = 0; i < k; ++i) v[i] = f32();
  }

  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0, params_at_ = 0;
  uint64_t time_ = 0;
  uint16_t num_params_ = 0;
  uint32_t num_records_ = 0, read_ = 0;
  const char* why_ = nullptr;
};

}  // namespace nnfc::m7_replay
