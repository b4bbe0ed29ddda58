// The flight battery (PX4's battery_status, the fields a ground station shows): what the board measures
// or, in SITL, what the simulator's battery model reports (sim/battery.h). Never published on a board
// without a battery sensor: the link then reports the battery as unknown.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct battery_status_s {
  static constexpr int kMaxCells = 14;  // MAVLink BATTERY_STATUS: 10 cells + 4 in the extension
  uint64_t timestamp;
  float voltage_v;                  // V, the pack at its terminals (under load)
  float current_a;                  // A, drawn from the pack (positive discharging)
  float discharged_mah;             // mAh drawn since start
  float remaining;                  // state of charge, 0..1
  float voltage_cell_v[kMaxCells];  // V per cell (the first cell_count)
  uint8_t cell_count;
  uint8_t warning;  // kWarning*
  bool connected;
  static constexpr uint8_t kWarningNone = 0, kWarningLow = 1, kWarningCritical = 2, kWarningEmergency = 3;
};
#define NNFC_F(m) NNFC_MSG_FIELD(battery_status_s, m)
NNFC_MSG_FORMAT(battery_status_s, "battery_status", NNFC_F(timestamp), NNFC_F(voltage_v), NNFC_F(current_a),
                NNFC_F(discharged_mah), NNFC_F(remaining), NNFC_F(voltage_cell_v), NNFC_F(cell_count), NNFC_F(warning),
                NNFC_F(connected))
#undef NNFC_F
}  // namespace nnfc::msg
