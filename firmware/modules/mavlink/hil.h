// Hardware in the loop over MAVLink 2 (issue 16): the firmware side of PX4's HITL messages, beside the
// link module and independent of it. In: HIL_SENSOR (the IMU: accel and gyro; time_usec is the step's
// time, fields_updated says whether the sample is new: 0 = a time step without one), ODOMETRY (the
// external pose, its time_usec the sample's time; applied with the next HIL_SENSOR), COMMAND_LONG and
// COMMAND_INT (as COMMAND_LONG, command_int.h) and PARAM_SET. Out: HIL_ACTUATOR_CONTROLS (one per HIL_SENSOR: the
// lockstep reply), COMMAND_ACK, PARAM_VALUE. The board acts on the events (its clock, topics, work queue); this module
// only speaks.
//
// HIL_ACTUATOR_CONTROLS.flags: bit 0 HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP (always set); nnfc's own bits
// above the defined ones: bit 32 = motor commands published this step (else controls hold the last
// ones), bits 40..47 = the commander's nav_state. mode: MAV_MODE_FLAG_HIL_ENABLED, plus SAFETY_ARMED.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modules/mavlink/link.h"
#include "modules/mavlink/parser.h"
#include "modules/mavlink/policy_upload.h"

namespace nnfc::mavlink {

namespace hsf = enums::hil_sensor_updated_flags;
inline constexpr uint32_t kHilFieldsAccel = hsf::kXacc | hsf::kYacc | hsf::kZacc;  // HIL_SENSOR fields_updated
inline constexpr uint32_t kHilFieldsGyro = hsf::kXgyro | hsf::kYgyro | hsf::kZgyro;
inline constexpr uint64_t kHilFlagLockstep = enums::hil_actuator_controls_flags::kLockstep;
inline constexpr uint64_t kHilFlagMotorsPublished = 1ull << 32;
inline constexpr int kHilNavStateShift = 40;
inline constexpr uint8_t kMavModeFlagHilEnabled = enums::mav_mode_flag::kHilEnabled,
                         kMavModeFlagSafetyArmed = enums::mav_mode_flag::kSafetyArmed;
// param1 = 2: shut down (the end of a HITL run).
inline constexpr uint16_t kMavCmdRebootShutdown = enums::mav_cmd::kPreflightRebootShutdown;

struct HilEvent {
  enum Kind : uint8_t { kNone, kSensor, kCommand, kParamSet };
  Kind kind = kNone;
  // kSensor: the step's time; the IMU sample (when imu) and the pose received since the last one.
  uint64_t time_usec = 0;
  bool imu = false;
  float accel[3] = {0, 0, 0}, gyro[3] = {0, 0, 0};
  bool odometry = false;
  uint64_t odometry_time_usec = 0;
  float position[3] = {0, 0, 0}, velocity[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
  // kCommand
  uint16_t command = 0;
  float param[7] = {0, 0, 0, 0, 0, 0, 0};
  uint8_t source_sysid = 0, source_compid = 0;
  // kParamSet
  char param_id[17] = {};
  float param_value = 0;
};

struct HilStats {
  uint32_t sensors_in = 0, odometry_in = 0, commands_in = 0, params_in = 0, ignored_in = 0;
  uint32_t frames_out = 0, write_short = 0;
  uint32_t ftp_in = 0, policy_switches = 0, policy_refusals = 0;
};

class HilPort {
 public:
  // home_alt_amsl: the AMSL altitude of home for COMMAND_INT's NAV_TAKEOFF (command_int.h). The HIL
  // board's vehicle_command param7 is metres above the arming point, as COMMAND_LONG carries it here;
  // with the default 0 a GLOBAL_RELATIVE_ALT(_INT) z and a GLOBAL(_INT) z both arrive as param7 unchanged.
  HilPort(ByteStream& stream, uint8_t sysid = 1, uint8_t compid = 1, float home_alt_amsl = 0)
      : stream_(stream), sender_(sysid, compid), home_alt_amsl_(home_alt_amsl) {}

  // Reads what the stream has (never blocks) until one event is complete: true with *e filled.
  bool poll(HilEvent* e);
  // The lockstep reply to a kSensor event.
  void send_actuators(uint64_t time_usec, const float* motors, int count, bool published, bool armed,
                      uint8_t nav_state);
  void send_ack(const HilEvent& command, uint8_t result);
  // PARAM_VALUE for a PARAM_SET: the stored value, or index 0xFFFF and NaN when the store refused it.
  void send_param(const char* id, float value, bool accepted);

  // Serves FTP uploads into the target's slot and MAV_CMD_USER_1 (policy_upload.h); nullptr: neither
  // (the switch is answered UNSUPPORTED, FTP requests NAKed as for a board without a slot).
  void set_policy_target(PolicyTarget* target) { uploads_.set_target(target); }
  void send_statustext(uint8_t severity, const char* text);

  const HilStats& stats() const { return stats_; }
  const ParserStats& parser_stats() const { return parser_.stats(); }

 private:
  bool handle(const Frame& f, HilEvent* e);
  // COMMAND_LONG, and COMMAND_INT as the COMMAND_LONG it stands for: the policy switch here, the rest
  // an event for the board.
  bool handle_command(const Frame& f, const msg::CommandLong& c, HilEvent* e);
  template <class M>
  void send(const M& m);

  ByteStream& stream_;
  Sender sender_;
  Parser parser_;
  HilStats stats_;
  HilEvent pending_;  // the pose waiting for its step's HIL_SENSOR
  PolicyUploadServer uploads_;
  uint16_t statustext_id_ = 0;
  float home_alt_amsl_ = 0;
};

}  // namespace nnfc::mavlink
