// Message structs for the ULog tests: the field layouts the flight stack's topics have (timestamp first,
// float vectors, flags that leave alignment holes), described the way the logger describes real topics.
#pragma once
#include <cstdint>

#include "core/msg_format.h"
#include "modules/logger/ulog_fields.h"

namespace nnfc::test {

// Leaves a 3-byte hole after `flag` and 2 bytes of trailing padding: both must be handled.
struct padded_s {
  uint64_t timestamp;
  uint8_t flag;
  float value;
  uint16_t arr[3];
};
inline constexpr nnfc::core::Field padded_fields[] = {NNFC_MSG_FIELD(padded_s, timestamp),
                                                      NNFC_MSG_FIELD(padded_s, flag), NNFC_MSG_FIELD(padded_s, value),
                                                      NNFC_MSG_FIELD(padded_s, arr)};
inline constexpr nnfc::core::MessageFormat padded_format = nnfc::core::make_format<padded_s>("padded", padded_fields);

struct attitude_s {
  uint64_t timestamp;
  float q[4];
};
inline constexpr nnfc::core::Field attitude_fields[] = {NNFC_MSG_FIELD(attitude_s, timestamp),
                                                        NNFC_MSG_FIELD(attitude_s, q)};
inline constexpr nnfc::core::MessageFormat attitude_format =
    nnfc::core::make_format<attitude_s>("vehicle_attitude", attitude_fields);

struct local_position_s {
  uint64_t timestamp;
  float x, y, z;
  float vx, vy, vz;
  bool xy_valid;
  bool z_valid;
  int8_t i8;
  int16_t i16;
  double d;
  int64_t i64;
  char name[5];
};
inline constexpr nnfc::core::Field local_position_fields[] = {
    NNFC_MSG_FIELD(local_position_s, timestamp), NNFC_MSG_FIELD(local_position_s, x),
    NNFC_MSG_FIELD(local_position_s, y),         NNFC_MSG_FIELD(local_position_s, z),
    NNFC_MSG_FIELD(local_position_s, vx),        NNFC_MSG_FIELD(local_position_s, vy),
    NNFC_MSG_FIELD(local_position_s, vz),        NNFC_MSG_FIELD(local_position_s, xy_valid),
    NNFC_MSG_FIELD(local_position_s, z_valid),   NNFC_MSG_FIELD(local_position_s, i8),
    NNFC_MSG_FIELD(local_position_s, i16),       NNFC_MSG_FIELD(local_position_s, d),
    NNFC_MSG_FIELD(local_position_s, i64),       NNFC_MSG_FIELD(local_position_s, name)};
inline constexpr nnfc::core::MessageFormat local_position_format =
    nnfc::core::make_format<local_position_s>("vehicle_local_position", local_position_fields);

static_assert(logger::check_format(padded_format) == logger::FormatError::None);
static_assert(logger::check_format(attitude_format) == logger::FormatError::None);
static_assert(logger::check_format(local_position_format) == logger::FormatError::None);

}  // namespace nnfc::test
