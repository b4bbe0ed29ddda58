// The MAVLink link module: what a PX4 ground station needs, over a byte stream the board provides
// (a UART on the Cortex-M7, a UDP socket in SITL: sitl/mavlink_udp.h). It reads topics and writes
// telemetry; it turns COMMAND_LONG into vehicle_command (the commander answers on vehicle_command_ack,
// which becomes COMMAND_ACK); it serves the parameter protocol from the board's Params; it feeds
// SET_POSITION_TARGET_LOCAL_NED into trajectory_setpoint while offboard or an external mode flies
// (the neural mode holds the last one; when they stop for COM_OF_LOSS_T the link switches to the mode
// COM_OBL_RC_ACT names: position or land, commander_params.h).
// Freestanding, heap-free: fixed-size inboxes, frames written through one stack buffer.
//
// Several links, one vehicle (PX4's SITL: a ground-station link and an onboard/API link): one Link per
// byte stream, each with its own sequence numbers, parser and loss counts, stream intervals, parameter
// list in progress, FTP session and signing timestamps; join them with share_vehicle() so that what
// belongs to the vehicle is shared: the signing key (set on one, set on all), and the setpoint stream
// (setpoints from any of them keep an external mode fed). Commands are told apart by their
// vehicle_command.source (command_source(LinkConfig::instance)): each COMMAND_ACK goes back on the link
// and to the peer its command came from.
//
// Modes: the board tells the link which commander mode ids exist and their PX4 custom_mode
// (add_mode(); link_modes.h does it from the commander's registry). custom_mode = main << 16 | sub << 24,
// PX4's numbers (px4_modes.h).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "core/context.h"
#include "modules/mavlink/ftp.h"
#include "modules/mavlink/parser.h"
#include "modules/mavlink/policy_upload.h"
#include "modules/mavlink/px4_modes.h"

namespace nnfc::mavlink {

// The board's byte stream. read() returns what is available now (0 if nothing; never blocks); write()
// takes one whole frame per call (a datagram on UDP) and returns the bytes taken (short: dropped).
// Answers: last_peer() names who sent what the last read() returned (0: unknown, or a line with one
// peer), and write_to() sends to such a peer (0, or a peer no longer known: as write()). A datagram
// stream answers a request's sender that way; a serial line has one peer: the defaults.
class ByteStream {
 public:
  virtual size_t read(uint8_t* buf, size_t capacity) = 0;
  virtual size_t write(const uint8_t* data, size_t size) = 0;
  virtual uint32_t last_peer() const { return 0; }
  virtual size_t write_to(uint32_t peer, const uint8_t* data, size_t size) {
    (void)peer;
    return write(data, size);
  }

 protected:
  ~ByteStream() = default;
};

// PX4's link modes (`mavlink start -m`): the default stream rates. kNormal: a ground station's (PX4's
// SITL GCS link, with its 50 Hz position and attitude); kOnboard: a companion computer's or an API's
// (MAVSDK, MAVROS; PX4's SITL API link): SYS_STATUS and EXTENDED_SYS_STATE at 5 Hz, GLOBAL_POSITION_INT
// at 50 Hz, VFR_HUD at 10 Hz (Link::onboard_interval_us()).
enum class LinkMode : uint8_t { kNormal, kOnboard };

struct LinkConfig {
  uint8_t sysid = 1;
  uint8_t compid = 1;  // MAV_COMP_ID_AUTOPILOT1
  // The fixed home: the local frame's origin on the globe (PX4 SITL's default, Zurich).
  double home_lat_deg = 47.397742;
  double home_lon_deg = 8.545594;
  float home_alt_amsl = 488.0f;  // m
  int params_per_run = 4;        // PARAM_VALUEs sent per run while a list is being sent
  // ACTUATOR_OUTPUT_STATUS and SERVO_OUTPUT_RAW carry what PX4 puts on its PWM outputs, in us, with
  // PX4's defaults (PWM_MAIN_DISn, PWM_MAIN_MINn, PWM_MAIN_MAXn): a motor command 0..1 maps linearly to
  // min..max; a stopped motor (NaN) and every motor while disarmed get the disarmed value.
  uint16_t pwm_disarmed = 1000;
  uint16_t pwm_min = 1000;
  uint16_t pwm_max = 2000;
  // Signing's timestamp at boot (10 us since 2015-01-01 UTC; SITL: the host's clock). 0 without a wall
  // clock: the timestamps then rise from SETUP_SIGNING's initial_timestamp and what the link hears.
  uint64_t signing_epoch = 0;
  uint8_t signing_link_id = 0;  // the link id in the frames this link signs
  LinkMode mode = LinkMode::kNormal;
  uint8_t instance = 0;  // which of the vehicle's links (0 .. Link::kMaxInstances - 1): its commands' source
};

struct LinkStats {
  uint32_t frames_in = 0;
  uint32_t frames_out = 0;
  uint32_t write_short = 0;  // frames the stream did not take whole
  uint32_t commands_in = 0;
  uint32_t acks_out = 0;
  uint32_t statustexts_out = 0;
  uint32_t setpoints_in = 0;  // SET_POSITION_TARGET_LOCAL_NED published to trajectory_setpoint
  uint32_t setpoints_ignored = 0;
  uint32_t inbox_dropped = 0;
  uint32_t unsigned_refused = 0;  // commands, parameter writes, setpoints, FTP and SETUP_SIGNING refused by signing
  uint32_t refusal_texts_dropped = 0;  // refusals past the STATUSTEXT flood limit (kRefusalTextBurst)
};

class Link final : public core::WorkItem {
 public:
  static constexpr int kMaxModes = 12;
  static constexpr uint8_t kCommandSource = 0x4D;   // vehicle_command.source of the first link's commands
  static constexpr uint8_t kFailoverSource = 0x4E;  // a link's own switch on setpoint loss (not acknowledged)
  static constexpr int kMaxInstances = 8;
  // vehicle_command.source of the commands of link `instance` (LinkConfig::instance): 0x4D, 0x50, 0x51, ...
  static constexpr uint8_t command_source(uint8_t instance) {
    return instance == 0 ? kCommandSource : static_cast<uint8_t>(0x4F + instance);
  }
  static constexpr uint32_t kRequestMessage = enums::mav_cmd::kRequestMessage;
  // AUTOPILOT_VERSION.capabilities (MAV_PROTOCOL_CAPABILITY): MAVLINK2, PARAM_FLOAT, PARAM_ENCODE_BYTEWISE
  // (int32 parameters' bytes in the float, as PX4), SET_POSITION_TARGET_LOCAL_NED, COMMAND_INT.
  static constexpr uint64_t kCapabilities =
      enums::mav_protocol_capability::kMavlink2 | enums::mav_protocol_capability::kParamFloat |
      enums::mav_protocol_capability::kParamEncodeBytewise |
      enums::mav_protocol_capability::kSetPositionTargetLocalNed | enums::mav_protocol_capability::kCommandInt;
  // With a policy target (set_policy_target).
  static constexpr uint64_t kCapabilityFtp = enums::mav_protocol_capability::kFtp;
  // MAV_CMD_USER_1: verify the uploaded policy and switch the neural mode to it (policy_upload.h).
  static constexpr uint16_t kCmdSwitchPolicy = ::nnfc::mavlink::kCmdSwitchPolicy;
  // AUTOPILOT_VERSION.flight_sw_version: the PX4 release whose conventions the link follows (1.15.0,
  // official: external modes and AVAILABLE_MODES), so a ground station's PX4 version checks pass.
  static constexpr uint32_t kFlightSwVersion = 1u << 24 | 15u << 16 | 0u << 8 | 255u;

  Link(core::Context& ctx, ByteStream& stream, const LinkConfig& config = {});
  // Subscribes, registers its inboxes; runs on every vehicle_angular_velocity (after the modules
  // registered before it). False if a topic refused a callback.
  bool init();
  // A commander mode: its id (nav_state), name (AVAILABLE_MODES) and PX4 custom_mode. False when full.
  bool add_mode(uint8_t nav_state, const char* name, uint32_t custom_mode);
  int mode_count() const { return mode_count_; }
  int listed_mode_count() const;  // those AVAILABLE_MODES lists
  // Enables FTP uploads and the policy switch (AUTOPILOT_VERSION then says FTP; policy_upload.h).
  void set_policy_target(PolicyTarget* target) { uploads_.set_target(target); }
  const ftp::Server& ftp() const { return uploads_.ftp(); }
  // MAVLink 2 signing: with a key (32 bytes; all zero: off) commands, parameter writes, setpoints, FTP
  // and SETUP_SIGNING must carry its valid signature; every frame sent is signed.
  // The key is the vehicle's: set on every link share_vehicle() joined (so is SETUP_SIGNING's).
  void set_signing_key(const uint8_t key[Signing::kKeyLength]);
  // Joins `other`'s vehicle: from then on they share the signing key and the setpoint stream (link.h's
  // top). Both must outlive the flight; give each a different LinkConfig::instance.
  void share_vehicle(Link& other);
  const Signing& signing() const { return signing_; }
  void run() override;

  const LinkStats& stats() const { return stats_; }
  const ParserStats& parser_stats() const { return parser_.stats(); }

 private:
  struct ModeEntry {
    uint8_t nav_state;
    uint32_t custom_mode;
    char name[16];
    uint8_t standard_mode;  // MAV_STANDARD_MODE; NON_STANDARD for an unlisted mode
    // false: a second mode under an earlier one's custom_mode (descend under land). As PX4 (its Descend
    // reports AUTO.LAND but is not among the modes it lists): not in AVAILABLE_MODES, CURRENT_MODE's
    // standard_mode NON_STANDARD, DO_SET_MODE selects the first one.
    bool listed;
  };
  template <class T, int N>
  struct Inbox final : core::PublishCallback {
    Link* owner = nullptr;
    const core::Topic<T>* topic = nullptr;
    T ring[N];
    int head = 0, count = 0;
    void on_publish() override;
    bool pop(T& out);
  };
  struct Pending {
    uint16_t command;
    uint8_t sysid, compid;
    uint32_t peer;  // ByteStream::last_peer() of the request: where its COMMAND_ACK goes
  };

  void receive();
  void handle(const Frame& f);
  bool refused_by_signing(const Frame& f);
  void handle_setup_signing(const Frame& f);
  void handle_command(const Frame& f, const msg::CommandLong& c);
  void handle_command_int(const Frame& f, const msg::CommandInt& c);
  void handle_setpoint(const msg::SetPositionTargetLocalNed& s);
  void handle_param_read(const Frame& f, const msg::ParamRequestRead& r);
  void handle_param_set(const msg::ParamSet& s);
  void handle_ftp(const Frame& f, const msg::FileTransferProtocol& m);
  void handle_switch_policy(const Frame& f, uint16_t command);
  void send_param(int index);
  void send_ack(uint16_t command, uint8_t result, uint8_t sysid, uint8_t compid);
  void refuse(uint16_t command, uint8_t result, uint8_t sysid, uint8_t compid, const char* why);
  void send_statustext(uint8_t severity, const char* text);
  void publish_command(uint16_t command, const float p[7], uint8_t sysid, uint8_t compid);
  void send_heartbeat();
  void send_available_modes(int index);  // 0: all
  void send_autopilot_version();
  void send_protocol_version();
  void send_modes_monitor();
  void handle_request_message(const Frame& f, const msg::CommandLong& c);
  void send_current_mode();
  void send_extended_sys_state();
  void send_home_position();
  // Streamed messages: their intervals (SET_MESSAGE_INTERVAL / GET_MESSAGE_INTERVAL, MESSAGE_INTERVAL).
  enum StreamIndex {
    kStreamSysStatus,
    kStreamAttitude,
    kStreamLocalPosition,
    kStreamGlobalPosition,
    kStreamAltitude,
    kStreamActuators,
    kStreamServoOutput,
    kStreamVfrHud,
    kStreamBattery,
    kStreamCurrentMode,
    kStreamModesMonitor,
    kStreamExtendedSysState,
    kStreamHomePosition,
    kStreamCount
  };
  struct StreamRate {
    uint32_t msgid = 0;
    int32_t default_us = 0;
    int32_t interval_us = 0;  // -1: disabled
    core::IntervalGate gate;
  };
  static constexpr int32_t kHeartbeatIntervalUs = 1000000;
  static StreamRate default_stream(int s);
  int stream_index(uint32_t msgid) const;  // -1: not streamed
  bool stream_due(int s, uint64_t now);
  int32_t message_interval_us(uint32_t msgid) const;  // MESSAGE_INTERVAL's: -1 disabled, 0 not sent
  void handle_set_message_interval(const Frame& f, const msg::CommandLong& c);
  void send_message_interval(uint32_t msgid);
  // A point of the local frame on the globe: the frame's origin at the fixed home (LinkConfig).
  void to_global(float x, float y, float z, int32_t* lat_e7, int32_t* lon_e7, float* amsl = nullptr) const;
  uint8_t landed_state() const;  // MAV_LANDED_STATE
  void send_telemetry(uint64_t now);
  bool stream_ready(int s);  // something to send (REQUEST_MESSAGE refuses the stream until then)
  void send_stream(int s, uint64_t now);
  void send_sys_status();
  void send_outputs(bool servo, uint64_t now);  // ACTUATOR_OUTPUT_STATUS, or SERVO_OUTPUT_RAW
  void send_vfr_hud(float amsl);
  // The PWM value (us) PX4 would output for motor i now (LinkConfig's pwm_*).
  uint16_t motor_pwm(int i) const;
  int motor_outputs() const;  // the airframe's motors, at most actuator_motors' kMaxMotors
  void send_battery_status();
  void drain_inboxes();
  // f(link) for every link of the vehicle (share_vehicle's ring), this one first.
  template <class F>
  void each_link(F f) {
    Link* l = this;
    do {
      f(*l);
      l = l->next_link_;
    } while (l != this);
  }
  void check_setpoint_loss(uint64_t now);
  static int32_t onboard_interval_us(uint32_t msgid);  // kOnboard's default; 0: as kNormal
  const ModeEntry* mode_by_nav_state(uint8_t nav_state) const;
  const ModeEntry* mode_by_custom(uint32_t custom_mode) const;
  uint32_t current_custom_mode() const;
  template <class M>
  void send(const M& m);

  core::Context& ctx_;
  ByteStream& stream_;
  LinkConfig config_;
  Parser parser_;
  Signing signing_;
  Sender sender_;
  LinkStats stats_;
  uint32_t reply_peer_ = 0;  // non-zero: send() goes to this peer (ByteStream::write_to), an answer
  ModeEntry modes_[kMaxModes] = {};
  int mode_count_ = 0;
  uint8_t modes_seq_ = 0;  // AVAILABLE_MODES_MONITOR.seq: changes with the set of modes
  PolicyUploadServer uploads_;

  Inbox<::nnfc::msg::vehicle_command_ack_s, 8> acks_;
  Inbox<::nnfc::msg::mode_status_s, 4> mode_statuses_;
  Pending pending_[8] = {};
  int pending_count_ = 0;

  core::Subscription<::nnfc::msg::vehicle_status_s> status_sub_;
  core::Subscription<::nnfc::msg::vehicle_attitude_s> att_sub_;
  core::Subscription<::nnfc::msg::vehicle_angular_velocity_s> angvel_sub_;
  core::Subscription<::nnfc::msg::vehicle_local_position_s> lpos_sub_;
  core::Subscription<::nnfc::msg::actuator_motors_s> motors_sub_;
  core::Subscription<::nnfc::msg::home_position_s> home_sub_;
  core::Subscription<::nnfc::msg::vehicle_thrust_setpoint_s> thrust_sub_;
  core::Subscription<::nnfc::msg::battery_status_s> battery_sub_;
  ::nnfc::msg::vehicle_status_s status_{};
  ::nnfc::msg::vehicle_attitude_s att_{};
  ::nnfc::msg::vehicle_angular_velocity_s angvel_{};
  ::nnfc::msg::vehicle_local_position_s lpos_{};
  ::nnfc::msg::actuator_motors_s motors_{};
  ::nnfc::msg::home_position_s home_{};
  ::nnfc::msg::battery_status_s battery_{};  // timestamp 0: no battery reported (unknown)
  uint64_t failsafe_reported_ = 0;           // nav_state_timestamp of the failsafe last reported
  uint32_t last_custom_mode_ = 0xFFFFFFFFu;

  // Setpoints fed to an external mode: when they stop for COM_OF_LOSS_T (the offboard limit, if the
  // store has it) on every link of the vehicle, the link switches to COM_OBL_RC_ACT's mode.
  uint64_t last_setpoint_us_ = 0;
  uint8_t setpoint_nav_state_ = 0xFF;
  int loss_param_ = -1;
  int loss_action_param_ = -1;  // COM_OBL_RC_ACT
  uint8_t command_source_ = kCommandSource;
  Link* next_link_ = this;        // the vehicle's links, a ring (share_vehicle)
  int param_next_ = -1;           // next index of a PARAM_REQUEST_LIST being answered; -1: none
  uint32_t param_list_peer_ = 0;  // who asked for it
  uint16_t statustext_id_ = 0;
  // STATUSTEXTs about refused frames: one per refusal, at most kRefusalTextBurst at once and
  // kRefusalTextsPerSecond on average (a flood of unsigned frames does not flood the link back).
  static constexpr int kRefusalTextBurst = 10;
  static constexpr uint64_t kRefusalTextIntervalUs = 100000;  // 10 a second
  uint64_t refusal_text_tat_us_ = 0;                          // when the next text would be on schedule (GCRA)
  bool refusal_text_due(uint64_t now_us);
  core::IntervalGate heartbeat_gate_;
  StreamRate streams_[kStreamCount];
};

}  // namespace nnfc::mavlink
