#include "modules/mavlink/link.h"

#include <math.h>
#include <string.h>

#include "core/text_builder.h"
#include "modules/commander/commander_params.h"
#include "modules/mavlink/command_int.h"
#include "modules/mavlink/statustext.h"

namespace nnfc::mavlink {

namespace {
// MAVLink enum values, from the generated header (node-mavlink's registry; none typed by hand).
namespace e = enums;
constexpr uint8_t kMavTypeQuadrotor = e::mav_type::kQuadrotor;
constexpr uint8_t kMavAutopilotPx4 = e::mav_autopilot::kPx4;
constexpr uint8_t kModeFlagCustom = e::mav_mode_flag::kCustomModeEnabled,
                  kModeFlagAuto = e::mav_mode_flag::kAutoEnabled, kModeFlagGuided = e::mav_mode_flag::kGuidedEnabled,
                  kModeFlagStabilize = e::mav_mode_flag::kStabilizeEnabled,
                  kModeFlagManualInput = e::mav_mode_flag::kManualInputEnabled,
                  kModeFlagSafetyArmed = e::mav_mode_flag::kSafetyArmed;
constexpr uint8_t kStateStandby = e::mav_state::kStandby, kStateActive = e::mav_state::kActive,
                  kStateCritical = e::mav_state::kCritical;
constexpr uint8_t kResultAccepted = e::mav_result::kAccepted, kResultDenied = e::mav_result::kDenied,
                  kResultUnsupported = e::mav_result::kUnsupported,
                  kResultTemporarilyRejected = e::mav_result::kTemporarilyRejected;
constexpr uint8_t kSeverityCritical = e::mav_severity::kCritical, kSeverityWarning = e::mav_severity::kWarning,
                  kSeverityNotice = e::mav_severity::kNotice, kSeverityInfo = e::mav_severity::kInfo;
constexpr uint8_t kParamTypeInt32 = e::mav_param_type::kInt32, kParamTypeReal32 = e::mav_param_type::kReal32;
constexpr uint8_t kFrameLocalNed = e::mav_frame::kLocalNed;
constexpr uint16_t kCmdNavLand = e::mav_cmd::kNavLand, kCmdNavTakeoff = e::mav_cmd::kNavTakeoff,
                   kCmdDoSetMode = e::mav_cmd::kDoSetMode, kCmdArmDisarm = e::mav_cmd::kComponentArmDisarm,
                   kCmdRequestProtocolVersion = e::mav_cmd::kRequestProtocolVersion,
                   kCmdRequestAutopilotCapabilities = e::mav_cmd::kRequestAutopilotCapabilities,
                   kCmdGetHomePosition = e::mav_cmd::kGetHomePosition,
                   kCmdSetMessageInterval = e::mav_cmd::kSetMessageInterval,
                   kCmdGetMessageInterval = e::mav_cmd::kGetMessageInterval;
namespace tm = e::position_target_typemask;
constexpr uint16_t kIgnorePos = tm::kXIgnore | tm::kYIgnore | tm::kZIgnore,
                   kIgnoreVel = tm::kVxIgnore | tm::kVyIgnore | tm::kVzIgnore,
                   kIgnoreAcc = tm::kAxIgnore | tm::kAyIgnore | tm::kAzIgnore, kIgnoreYaw = tm::kYawIgnore,
                   kIgnoreYawRate = tm::kYawRateIgnore;
// SYS_STATUS: the sensors and the controllers the firmware runs (rate, attitude, altitude, position).
namespace ss = e::mav_sys_status_sensor;
constexpr uint32_t kSensors = ss::kSensor3dGyro | ss::kSensor3dAccel | ss::kSensorAngularRateControl |
                              ss::kSensorAttitudeStabilization | ss::kSensorZAltitudeControl |
                              ss::kSensorXyPositionControl | ss::kSensorMotorOutputs;
constexpr double kEarthRadius = 6371000.0;  // m, spherical (small offsets from the fixed home)
constexpr double kPi = 3.14159265358979323846;

float nan_f() { return __builtin_nanf(""); }
// The estimate's heading (rad, -pi..pi) in degrees 0..360, 0 when it has none (NaN).
float heading_deg(float rad) {
  if (!isfinite(rad)) return 0;
  const float d = rad * 180.f / static_cast<float>(kPi);
  return d < 0 ? d + 360.f : d;
}
// SYS_STATUS's and BATTERY_STATUS's battery fields: cA and %.
int16_t current_ca(const ::nnfc::msg::battery_status_s& b) {
  return static_cast<int16_t>(lrintf(fminf(b.current_a * 100.f, 32767.f)));
}
int8_t remaining_pct(const ::nnfc::msg::battery_status_s& b) {
  return static_cast<int8_t>(lrintf(b.remaining * 100.f));
}
bool targets(uint8_t sys, uint8_t comp, const LinkConfig& c) {
  return (sys == 0 || sys == c.sysid) && (comp == 0 || comp == c.compid);
}
}  // namespace

template <class T, int N>
void Link::Inbox<T, N>::on_publish() {
  if (count == N) {
    ++owner->stats_.inbox_dropped;
    return;
  }
  ring[(head + count) % N] = topic->latest();
  ++count;
  owner->schedule();
}

template <class T, int N>
bool Link::Inbox<T, N>::pop(T& out) {
  if (count == 0) return false;
  out = ring[head];
  head = (head + 1) % N;
  --count;
  return true;
}

Link::Link(core::Context& ctx, ByteStream& stream, const LinkConfig& config)
    : core::WorkItem(ctx.queue), ctx_(ctx), stream_(stream), config_(config), sender_(config.sysid, config.compid) {
  parser_.set_signing(&signing_);
  signing_.set_link_id(config.signing_link_id);
  acks_.owner = this;
  mode_statuses_.owner = this;
  command_source_ = command_source(config.instance);
  for (int i = 0; i < kStreamCount; ++i) {
    streams_[i] = default_stream(i);
    const int32_t onboard = config.mode == LinkMode::kOnboard ? onboard_interval_us(streams_[i].msgid) : 0;
    if (onboard) streams_[i].default_us = streams_[i].interval_us = onboard;
  }
}

// PX4's onboard mode where it streams faster than a ground station's link (PX4's SITL GCS link already
// has 50 Hz attitude and local position, as kNormal here).
int32_t Link::onboard_interval_us(uint32_t msgid) {
  switch (msgid) {
    case msg::SysStatus::kId:
    case msg::ExtendedSysState::kId:
      return 200000;  // 5 Hz
    case msg::GlobalPositionInt::kId:
      return 20000;  // 50 Hz
    case msg::VfrHud::kId:
      return 100000;  // 10 Hz
    default:
      return 0;
  }
}

void Link::set_signing_key(const uint8_t key[Signing::kKeyLength]) {
  each_link([&](Link& l) { l.signing_.set_key(key); });
}

void Link::share_vehicle(Link& other) {
  if (&other == this) return;
  for (Link* l = other.next_link_; l != &other; l = l->next_link_)
    if (l == this) return;  // already one vehicle
  // Splice this ring after `other`: both rings become one.
  Link* after = other.next_link_;
  other.next_link_ = next_link_;
  next_link_ = after;
}

bool Link::init() {
  auto& t = ctx_.topics;
  acks_.topic = &t.vehicle_command_ack;
  mode_statuses_.topic = &t.mode_status;
  status_sub_.subscribe(t.vehicle_status);
  att_sub_.subscribe(t.vehicle_attitude);
  angvel_sub_.subscribe(t.vehicle_angular_velocity);
  lpos_sub_.subscribe(t.vehicle_local_position);
  motors_sub_.subscribe(t.actuator_motors);
  home_sub_.subscribe(t.home_position);
  thrust_sub_.subscribe(t.vehicle_thrust_setpoint);
  battery_sub_.subscribe(t.battery_status);
  loss_param_ = ctx_.params.find("COM_OF_LOSS_T");
  loss_action_param_ = ctx_.params.find("COM_OBL_RC_ACT");
  return t.vehicle_command_ack.register_callback(acks_) && t.mode_status.register_callback(mode_statuses_) &&
         trigger_on(t.vehicle_angular_velocity);
}

// The streamed messages and their default intervals (PX4's rates); SET_MESSAGE_INTERVAL changes them.
Link::StreamRate Link::default_stream(int s) {
  // SERVO_OUTPUT_RAW 1 Hz, VFR_HUD 4 Hz, BATTERY_STATUS 0.5 Hz: PX4's rates on a ground station link
  // (its "normal" MAVLink mode).
  static constexpr uint32_t kIds[kStreamCount] = {msg::SysStatus::kId,
                                                  msg::AttitudeQuaternion::kId,
                                                  msg::LocalPositionNed::kId,
                                                  msg::GlobalPositionInt::kId,
                                                  msg::Altitude::kId,
                                                  msg::ActuatorOutputStatus::kId,
                                                  msg::ServoOutputRaw::kId,
                                                  msg::VfrHud::kId,
                                                  msg::BatteryStatus::kId,
                                                  msg::CurrentMode::kId,
                                                  msg::AvailableModesMonitor::kId,
                                                  msg::ExtendedSysState::kId,
                                                  msg::HomePosition::kId};
  static constexpr int32_t kDefaultUs[kStreamCount] = {1000000, 20000,   33333,   100000,  100000,  100000, 1000000,
                                                       250000,  2000000, 1000000, 1000000, 1000000, 2000000};
  StreamRate r;
  r.msgid = kIds[s];
  r.default_us = r.interval_us = kDefaultUs[s];
  return r;
}

int Link::stream_index(uint32_t msgid) const {
  for (int i = 0; i < kStreamCount; ++i)
    if (streams_[i].msgid == msgid) return i;
  return -1;
}

bool Link::stream_due(int s, uint64_t now) {
  StreamRate& r = streams_[s];
  return r.interval_us > 0 && r.gate.due(now, static_cast<uint64_t>(r.interval_us));
}

int32_t Link::message_interval_us(uint32_t msgid) const {
  if (msgid == msg::Heartbeat::kId) return kHeartbeatIntervalUs;
  const int s = stream_index(msgid);
  return s < 0 ? 0 : streams_[s].interval_us;  // 0: not available; -1: disabled
}

// MAV_CMD_SET_MESSAGE_INTERVAL (511): param1 the message id, param2 the interval in us (-1 off, 0 the
// default). Only the streamed messages; the heartbeat stays at 1 Hz (ground stations time out on it).
void Link::handle_set_message_interval(const Frame& f, const msg::CommandLong& c) {
  const uint32_t id =
      isfinite(c.param1) && c.param1 >= 0 && c.param1 < 16777216.f ? static_cast<uint32_t>(c.param1) : 0xFFFFFFFFu;
  const int s = stream_index(id);
  char why[80];
  if (s < 0) {
    core::TextBuilder(why, sizeof why)
        .put("SET_MESSAGE_INTERVAL: message ")
        .put_uint(id)
        .put(id == msg::Heartbeat::kId ? " is fixed at 1 Hz" : " is not streamed");
    return refuse(c.command, kResultDenied, f.sysid, f.compid, why);
  }
  const float v = c.param2;
  if (!(isfinite(v) && (v == -1.f || (v >= 0 && v <= 2147483647.f)))) {
    return refuse(c.command, kResultDenied, f.sysid, f.compid, "SET_MESSAGE_INTERVAL: interval not -1, 0 or > 0 us");
  }
  StreamRate& r = streams_[s];
  r.interval_us = v == 0 ? r.default_us : v < 0 ? -1 : static_cast<int32_t>(v);
  if (r.interval_us == 0) r.interval_us = 1;  // under 1 us: as often as the link runs
  r.gate.reset();                             // the new rate from now
  send_ack(c.command, kResultAccepted, f.sysid, f.compid);
}

void Link::send_message_interval(uint32_t msgid) {
  msg::MessageInterval m;
  m.message_id = static_cast<uint16_t>(msgid);
  m.interval_us = message_interval_us(msgid);
  send(m);
}

bool Link::add_mode(uint8_t nav_state, const char* name, uint32_t custom_mode) {
  if (mode_count_ >= kMaxModes || custom_mode == 0) return false;
  const bool listed = mode_by_custom(custom_mode) == nullptr;  // DO_SET_MODE finds the first one
  ModeEntry& m = modes_[mode_count_++];
  m.listed = listed;
  m.standard_mode = listed ? px4::standard_mode(custom_mode) : enums::mav_standard_mode::kNonStandard;
  m.nav_state = nav_state;
  m.custom_mode = custom_mode;
  core::TextBuilder(m.name, sizeof m.name).put(name);
  ++modes_seq_;
  return true;
}

int Link::listed_mode_count() const {
  int n = 0;
  for (int i = 0; i < mode_count_; ++i) n += modes_[i].listed;
  return n;
}

const Link::ModeEntry* Link::mode_by_nav_state(uint8_t nav_state) const {
  for (int i = 0; i < mode_count_; ++i)
    if (modes_[i].nav_state == nav_state) return &modes_[i];
  return nullptr;
}

const Link::ModeEntry* Link::mode_by_custom(uint32_t custom_mode) const {
  for (int i = 0; i < mode_count_; ++i)
    if (modes_[i].custom_mode == custom_mode) return &modes_[i];
  return nullptr;
}

uint32_t Link::current_custom_mode() const {
  const ModeEntry* m = mode_by_nav_state(status_.nav_state);
  return m ? m->custom_mode : 0;
}

template <class M>
void Link::send(const M& m) {
  uint8_t buf[kMaxFrameLength];
  static constexpr uint8_t kPlaceholder[kSignatureLength] = {};
  const size_t n = sender_.send(m, buf, sizeof buf, signing_.enabled() ? kPlaceholder : nullptr);
  if (n == 0) return;
  signing_.sign(buf, n);
  ++stats_.frames_out;
  if ((reply_peer_ ? stream_.write_to(reply_peer_, buf, n) : stream_.write(buf, n)) != n) ++stats_.write_short;
}

void Link::run() {
  const uint64_t now = ctx_.clock.now_us();
  if (config_.signing_epoch != 0) signing_.advance(config_.signing_epoch + now / 10);
  status_sub_.copy(status_);
  receive();
  drain_inboxes();
  check_setpoint_loss(now);
  send_telemetry(now);
  reply_peer_ = param_list_peer_;
  for (int i = 0; i < config_.params_per_run && param_next_ >= 0; ++i) {
    send_param(param_next_);
    if (++param_next_ >= ctx_.params.count()) param_next_ = -1;
  }
  reply_peer_ = 0;
}

void Link::receive() {
  uint8_t buf[kMaxFrameLength];
  for (int reads = 0; reads < 32; ++reads) {
    const size_t n = stream_.read(buf, sizeof buf);
    if (n == 0) break;
    // What handle() sends now answers this read's sender (ByteStream::write_to); the rest streams.
    reply_peer_ = stream_.last_peer();
    parser_.push(buf, n, [this](const Frame& f) { handle(f); });
    reply_peer_ = 0;
  }
}

void Link::handle(const Frame& f) {
  ++stats_.frames_in;
  if (f.sysid == config_.sysid && f.compid == config_.compid) return;  // our own echo
  if (refused_by_signing(f)) return;
  switch (f.msgid) {
    case msg::SetupSigning::kId:
      handle_setup_signing(f);
      break;
    case msg::CommandLong::kId: {
      const auto c = f.as<msg::CommandLong>();
      if (targets(c.target_system, c.target_component, config_)) handle_command(f, c);
      break;
    }
    case msg::CommandInt::kId: {
      const auto c = f.as<msg::CommandInt>();
      if (targets(c.target_system, c.target_component, config_)) handle_command_int(f, c);
      break;
    }
    case msg::ParamRequestList::kId: {
      const auto r = f.as<msg::ParamRequestList>();
      if (!targets(r.target_system, r.target_component, config_)) break;
      param_next_ = ctx_.params.count() > 0 ? 0 : -1;
      param_list_peer_ = reply_peer_;
      break;
    }
    case msg::ParamRequestRead::kId: {
      const auto r = f.as<msg::ParamRequestRead>();
      if (targets(r.target_system, r.target_component, config_)) handle_param_read(f, r);
      break;
    }
    case msg::ParamSet::kId: {
      const auto s = f.as<msg::ParamSet>();
      if (targets(s.target_system, s.target_component, config_)) handle_param_set(s);
      break;
    }
    case msg::FileTransferProtocol::kId: {
      const auto m = f.as<msg::FileTransferProtocol>();
      if (targets(m.target_system, m.target_component, config_)) handle_ftp(f, m);
      break;
    }
    case msg::MissionRequestList::kId: {
      // No missions, fences or rally points: an empty list of the type asked for ends the transfer.
      const auto r = f.as<msg::MissionRequestList>();
      if (!targets(r.target_system, r.target_component, config_)) break;
      msg::MissionCount c;
      c.target_system = f.sysid;
      c.target_component = f.compid;
      c.mission_type = r.mission_type;
      send(c);
      break;
    }
    case msg::SetPositionTargetLocalNed::kId: {
      const auto s = f.as<msg::SetPositionTargetLocalNed>();
      if (targets(s.target_system, s.target_component, config_)) handle_setpoint(s);
      break;
    }
    default:
      break;  // heartbeats of the ground station and everything else: nothing to do
  }
}

// With a key, what changes the vehicle needs the key's signature; telemetry requests and heartbeats
// do not (the answers are signed anyway). Every refusal is answered: a COMMAND_ACK DENIED for a command,
// and a STATUSTEXT saying what was refused and why, to the sender (limited only against floods).
bool Link::refused_by_signing(const Frame& f) {
  if (!signing_.enabled() || f.signature_check == SignatureCheck::kValid) return false;
  const char* what = nullptr;
  switch (f.msgid) {
    case msg::CommandLong::kId:
      what = "COMMAND_LONG";
      break;
    case msg::CommandInt::kId:
      what = "COMMAND_INT";
      break;
    case msg::ParamSet::kId:
      what = "PARAM_SET";
      break;
    case msg::FileTransferProtocol::kId:
      what = "FTP";
      break;
    case msg::SetPositionTargetLocalNed::kId:
      what = "SET_POSITION_TARGET";
      break;
    case msg::SetupSigning::kId:
      what = "SETUP_SIGNING";
      break;
    default:
      return false;
  }
  ++stats_.unsigned_refused;
  if (f.msgid == msg::CommandLong::kId) {
    const auto c = f.as<msg::CommandLong>();
    if (targets(c.target_system, c.target_component, config_)) send_ack(c.command, kResultDenied, f.sysid, f.compid);
  }
  if (f.msgid == msg::CommandInt::kId) {
    const auto c = f.as<msg::CommandInt>();
    if (targets(c.target_system, c.target_component, config_)) send_ack(c.command, kResultDenied, f.sysid, f.compid);
  }
  if (refusal_text_due(ctx_.clock.now_us())) {
    char why[50];
    core::TextBuilder(why, sizeof why).put(what).put(" refused: ").put(to_string(f.signature_check));
    send_statustext(kSeverityWarning, why);
  }
  return true;
}

bool Link::refusal_text_due(uint64_t now_us) {
  if (refusal_text_tat_us_ < now_us) refusal_text_tat_us_ = now_us;
  if (refusal_text_tat_us_ - now_us > (kRefusalTextBurst - 1) * kRefusalTextIntervalUs) {
    ++stats_.refusal_texts_dropped;
    return false;
  }
  refusal_text_tat_us_ += kRefusalTextIntervalUs;
  return true;
}

// SETUP_SIGNING (256): here only while no key is set (any link) or signed with the current key
// (refused_by_signing). An all-zero key turns signing off.
void Link::handle_setup_signing(const Frame& f) {
  const auto m = f.as<msg::SetupSigning>();
  if (!targets(m.target_system, m.target_component, config_)) return;
  set_signing_key(m.secret_key);  // the vehicle's key: every link's
  each_link([&](Link& l) { l.signing_.advance(m.initial_timestamp); });
  send_statustext(kSeverityNotice, signing_.enabled() ? "MAVLink signing on" : "MAVLink signing off");
}

void Link::send_ack(uint16_t command, uint8_t result, uint8_t sysid, uint8_t compid) {
  msg::CommandAck a;
  a.command = command;
  a.result = result;
  a.target_system = sysid;
  a.target_component = compid;
  send(a);
  ++stats_.acks_out;
}

void Link::refuse(uint16_t command, uint8_t result, uint8_t sysid, uint8_t compid, const char* why) {
  send_ack(command, result, sysid, compid);
  send_statustext(result == kResultUnsupported ? kSeverityInfo : kSeverityWarning, why);
}

void Link::send_statustext(uint8_t severity, const char* text) {
  send_statustext_chunks(severity, text, &statustext_id_, [&](const msg::Statustext& s) {
    send(s);
    ++stats_.statustexts_out;
  });
}

void Link::publish_command(uint16_t command, const float p[7], uint8_t sysid, uint8_t compid) {
  if (pending_count_ == static_cast<int>(sizeof pending_ / sizeof pending_[0])) {
    // Too many unanswered: forget the oldest (its answer, if it ever comes, goes to the broadcast target).
    memmove(&pending_[0], &pending_[1], sizeof pending_ - sizeof pending_[0]);
    --pending_count_;
  }
  pending_[pending_count_++] = Pending{command, sysid, compid, reply_peer_};
  ::nnfc::msg::vehicle_command_s v{};
  v.timestamp = ctx_.clock.now_us();
  v.command = command;
  v.param1 = p[0], v.param2 = p[1], v.param3 = p[2], v.param4 = p[3], v.param5 = p[4], v.param6 = p[5], v.param7 = p[6];
  v.source = command_source_;
  ctx_.topics.vehicle_command.publish(v);
}

void Link::handle_command(const Frame& f, const msg::CommandLong& c) {
  ++stats_.commands_in;
  float p[7] = {c.param1, c.param2, c.param3, c.param4, c.param5, c.param6, c.param7};
  char why[64];
  switch (c.command) {
    case kCmdArmDisarm:
    case kCmdNavLand:
      return publish_command(c.command, p, f.sysid, f.compid);
    case kCmdNavTakeoff: {
      // MAVLink's param7 is the altitude AMSL; the commander takes metres above the arming point.
      // Not above the fixed home (or NaN): the commander's MIS_TAKEOFF_ALT.
      const float rel = isfinite(c.param7) ? c.param7 - config_.home_alt_amsl : nan_f();
      p[6] = rel > 0 ? rel : nan_f();
      return publish_command(c.command, p, f.sysid, f.compid);
    }
    case kCmdDoSetMode: {
      // param1: MAV_MODE_FLAG bits (custom mode enabled), param2: PX4 main mode, param3: sub mode.
      if (!(isfinite(c.param1) && c.param1 >= 0 && c.param1 < 256) || !(static_cast<int>(c.param1) & kModeFlagCustom))
        return refuse(c.command, kResultUnsupported, f.sysid, f.compid, "DO_SET_MODE: only custom (PX4) modes");
      if (!(c.param2 >= 0 && c.param2 < 256 && c.param3 >= 0 && c.param3 < 256)) {
        return refuse(c.command, kResultDenied, f.sysid, f.compid, "DO_SET_MODE: mode numbers out of range");
      }
      const uint32_t custom = px4::custom_mode(static_cast<uint8_t>(c.param2), static_cast<uint8_t>(c.param3));
      const ModeEntry* m = mode_by_custom(custom);
      if (!m) {
        core::TextBuilder(why, sizeof why)
            .put("DO_SET_MODE: no mode ")
            .put_int(static_cast<int>(c.param2))
            .put(".")
            .put_int(static_cast<int>(c.param3));
        return refuse(c.command, kResultDenied, f.sysid, f.compid, why);
      }
      float q[7] = {static_cast<float>(m->nav_state), 0, 0, 0, 0, 0, 0};
      return publish_command(c.command, q, f.sysid, f.compid);
    }
    case kRequestMessage:
      return handle_request_message(f, c);
    case kCmdSwitchPolicy:
      return handle_switch_policy(f, c.command);
    case kCmdRequestAutopilotCapabilities:  // the older way to ask (QGC falls back to it)
      send_ack(c.command, kResultAccepted, f.sysid, f.compid);
      return send_autopilot_version();
    case kCmdRequestProtocolVersion:
      send_ack(c.command, kResultAccepted, f.sysid, f.compid);
      return send_protocol_version();
    case kCmdSetMessageInterval:
      return handle_set_message_interval(f, c);
    case kCmdGetMessageInterval: {
      const bool valid = isfinite(c.param1) && c.param1 >= 0 && c.param1 < 65536.f;
      if (!valid)
        return refuse(c.command, kResultDenied, f.sysid, f.compid, "GET_MESSAGE_INTERVAL: no such message id");
      send_ack(c.command, kResultAccepted, f.sysid, f.compid);
      return send_message_interval(static_cast<uint32_t>(c.param1));
    }
    case kCmdGetHomePosition:  // the older way to ask (REQUEST_MESSAGE 242)
      send_ack(c.command, kResultAccepted, f.sysid, f.compid);
      return send_home_position();
    default:
      core::TextBuilder(why, sizeof why).put("command ").put_int(static_cast<int>(c.command)).put(" unsupported");
      return refuse(c.command, kResultUnsupported, f.sysid, f.compid, why);
  }
}

// COMMAND_INT (75): the same commands as COMMAND_LONG, the same answers (command_int.h, shared with the
// HIL port); a NAV_TAKEOFF in a frame that is not global is refused.
void Link::handle_command_int(const Frame& f, const msg::CommandInt& c) {
  msg::CommandLong l;
  const char* why = nullptr;
  if (!command_long_from_int(c, config_.home_alt_amsl, &l, &why)) {
    ++stats_.commands_in;
    return refuse(c.command, kResultDenied, f.sysid, f.compid, why);
  }
  handle_command(f, l);
}

void Link::handle_request_message(const Frame& f, const msg::CommandLong& c) {
  const uint32_t id = isfinite(c.param1) && c.param1 >= 0 ? static_cast<uint32_t>(c.param1) : 0xFFFFFFFFu;
  const auto accept = [&]() { send_ack(c.command, kResultAccepted, f.sysid, f.compid); };
  char why[64];
  switch (id) {
    case msg::AvailableModes::kId: {
      const int index = isfinite(c.param2) ? static_cast<int>(c.param2) : 0;
      if (index < 0 || index > mode_count_)
        return refuse(c.command, kResultDenied, f.sysid, f.compid, "AVAILABLE_MODES: no mode of that index");
      accept();
      return send_available_modes(index);
    }
    case msg::Heartbeat::kId:
      accept();
      return send_heartbeat();
    case msg::AutopilotVersion::kId:
      accept();
      return send_autopilot_version();
    case msg::ProtocolVersion::kId:
      accept();
      return send_protocol_version();
    default: {
      // A streamed message: one now, its interval unchanged. Refused while there is nothing to report.
      const int s = stream_index(id);
      if (s < 0) {
        core::TextBuilder(why, sizeof why)
            .put("REQUEST_MESSAGE: message ")
            .put_uint(id)
            .put(" not sent by this vehicle");
        return refuse(c.command, kResultUnsupported, f.sysid, f.compid, why);
      }
      if (!stream_ready(s)) {
        if (s == kStreamBattery)
          return refuse(c.command, kResultUnsupported, f.sysid, f.compid,
                        "REQUEST_MESSAGE: this vehicle has no battery");
        core::TextBuilder(why, sizeof why).put("REQUEST_MESSAGE: message ").put_uint(id).put(" has no data yet");
        return refuse(c.command, kResultTemporarilyRejected, f.sysid, f.compid, why);
      }
      accept();
      return send_stream(s, ctx_.clock.now_us());
    }
  }
}

void Link::handle_ftp(const Frame& f, const msg::FileTransferProtocol& m) {
  msg::FileTransferProtocol r;
  r.target_system = f.sysid;
  r.target_component = f.compid;
  uint8_t severity = kSeverityWarning;
  char why[96];
  uploads_.handle_ftp(m.payload, r.payload, &severity, why, sizeof why);
  send(r);
  if (why[0]) send_statustext(severity, why);
}

void Link::handle_switch_policy(const Frame& f, uint16_t command) {
  uint8_t severity = kSeverityWarning;
  char why[160];
  const uint8_t result = uploads_.switch_policy(&severity, why, sizeof why);
  send_ack(command, result, f.sysid, f.compid);
  send_statustext(severity, why);
}

void Link::handle_setpoint(const msg::SetPositionTargetLocalNed& s) {
  const uint32_t custom = current_custom_mode();
  const bool offboard = px4::main_mode(custom) == px4::kMainOffboard;
  const bool external = px4::main_mode(custom) == px4::kMainAuto && px4::sub_mode(custom) >= px4::kAutoExternal1;
  const bool has_pos = (s.type_mask & kIgnorePos) == 0;
  // External modes (the neural mode) fly to a position; offboard also takes velocity-only setpoints.
  if (!(offboard || external) || s.coordinate_frame != kFrameLocalNed || (external && !has_pos)) {
    ++stats_.setpoints_ignored;
    return;
  }
  const float nan = nan_f();
  ::nnfc::msg::trajectory_setpoint_s t{};
  t.timestamp = ctx_.clock.now_us();
  const float pos[3] = {s.x, s.y, s.z}, vel[3] = {s.vx, s.vy, s.vz}, acc[3] = {s.afx, s.afy, s.afz};
  for (int i = 0; i < 3; ++i) {
    t.position[i] = (s.type_mask & (1u << i)) ? nan : pos[i];
    t.velocity[i] = (s.type_mask & (8u << i)) ? nan : vel[i];
    t.acceleration[i] = (s.type_mask & (64u << i)) ? nan : acc[i];
    t.jerk[i] = nan;
  }
  (void)kIgnoreVel;
  (void)kIgnoreAcc;
  const float held_yaw = ctx_.topics.trajectory_setpoint.latest().yaw;
  t.yaw = (s.type_mask & kIgnoreYaw) ? (isfinite(held_yaw) ? held_yaw : lpos_.heading) : s.yaw;
  t.yawspeed = (s.type_mask & kIgnoreYawRate) ? nan : s.yaw_rate;
  for (int i = 0; i < 3; ++i) {
    if ((isfinite(t.position[i]) && fabsf(t.position[i]) > 1e4f) || isinf(t.velocity[i]) || isinf(t.acceleration[i])) {
      ++stats_.setpoints_ignored;  // nonsense from outside never reaches the controllers
      return;
    }
  }
  if (!isfinite(t.yaw)) t.yaw = nan;
  ++stats_.setpoints_in;
  last_setpoint_us_ = t.timestamp;
  setpoint_nav_state_ = status_.nav_state;
  ctx_.topics.trajectory_setpoint.publish(t);
}

void Link::send_param(int index) {
  const core::Params& p = ctx_.params;
  if (index < 0 || index >= p.count()) return;
  msg::ParamValue v;
  const core::ParamDef& d = p.def(index);
  // 16 characters fill the field without a terminator, as MAVLink allows.
  for (size_t i = 0; i < sizeof v.param_id && d.name[i]; ++i) v.param_id[i] = d.name[i];
  if (d.type == core::ParamType::Int32) {
    // PX4's convention: an int32 parameter's bytes in the float field.
    const int32_t i = p.get_int(index);
    memcpy(&v.param_value, &i, sizeof i);
    v.param_type = kParamTypeInt32;
  } else {
    v.param_value = p.get(index);
    v.param_type = kParamTypeReal32;
  }
  v.param_count = static_cast<uint16_t>(p.count());
  v.param_index = static_cast<uint16_t>(index);
  send(v);
}

void Link::handle_param_read(const Frame&, const msg::ParamRequestRead& r) {
  int index = r.param_index;
  char name[17];
  memcpy(name, r.param_id, 16);
  name[16] = '\0';
  if (index < 0) index = ctx_.params.find(name);
  if (index < 0 || index >= ctx_.params.count()) {
    char why[64];
    core::TextBuilder(why, sizeof why).put("PARAM_REQUEST_READ: unknown parameter ").put(name);
    return send_statustext(kSeverityWarning, why);
  }
  send_param(index);
}

void Link::handle_param_set(const msg::ParamSet& s) {
  char name[17];
  memcpy(name, s.param_id, 16);
  name[16] = '\0';
  const int index = ctx_.params.find(name);
  char why[64];
  if (index < 0) {
    core::TextBuilder(why, sizeof why).put("PARAM_SET: unknown parameter ").put(name);
    return send_statustext(kSeverityWarning, why);
  }
  float value = s.param_value;
  if (ctx_.params.def(index).type == core::ParamType::Int32) {
    int32_t i;
    memcpy(&i, &s.param_value, sizeof i);
    value = static_cast<float>(i);
  }
  const core::ParamResult r = ctx_.params.set(index, value);
  if (r != core::ParamResult::Ok) {
    core::TextBuilder t(why, sizeof why);
    t.put("PARAM_SET ").put(name).put(": ").put(core::to_string(r));
    const core::ParamDef& d = ctx_.params.def(index);
    if (r == core::ParamResult::OutOfRange && d.type == core::ParamType::Int32)  // e.g. COM_OBL_RC_ACT's 0 .. 5
      t.put(" (").put_int(static_cast<int32_t>(d.min)).put(" .. ").put_int(static_cast<int32_t>(d.max)).put(")");
    send_statustext(kSeverityWarning, why);
  }
  send_param(index);  // the value now in force (the old one when refused)
  // A change is announced on the vehicle's other links too, as PX4 does, so their stations' lists stay true.
  if (r == core::ParamResult::Ok)
    each_link([&](Link& l) {
      if (&l != this) l.send_param(index);
    });
}

void Link::send_heartbeat() {
  msg::Heartbeat h;
  h.type = kMavTypeQuadrotor;
  h.autopilot = kMavAutopilotPx4;
  const uint32_t custom = current_custom_mode();
  h.custom_mode = custom;
  uint8_t base = kModeFlagCustom;
  switch (px4::main_mode(custom)) {
    case px4::kMainPosctl:
      base |= kModeFlagManualInput | kModeFlagStabilize | kModeFlagGuided;
      break;
    case px4::kMainAuto:
    case px4::kMainOffboard:
      base |= kModeFlagAuto | kModeFlagGuided | kModeFlagStabilize;
      break;
    default:
      break;
  }
  const bool armed = status_.arming_state == ::nnfc::msg::vehicle_status_s::kArmingStateArmed;
  if (armed) base |= kModeFlagSafetyArmed;
  h.base_mode = base;
  h.system_status = status_.failsafe && armed ? kStateCritical : armed ? kStateActive : kStateStandby;
  h.mavlink_version = 3;
  send(h);
}

void Link::send_available_modes(int index) {
  const int count = listed_mode_count();
  int k = 0;
  for (int i = 0; i < mode_count_; ++i) {
    if (!modes_[i].listed) continue;
    ++k;
    if (index != 0 && index != k) continue;
    msg::AvailableModes a;
    a.number_modes = static_cast<uint8_t>(count);
    a.mode_index = static_cast<uint8_t>(k);
    a.standard_mode = modes_[i].standard_mode;
    a.custom_mode = modes_[i].custom_mode;
    a.properties = 0;
    core::TextBuilder(a.mode_name, sizeof a.mode_name).put(modes_[i].name);
    send(a);
  }
}

void Link::send_autopilot_version() {
  msg::AutopilotVersion v;
  v.capabilities = kCapabilities | (uploads_.enabled() ? kCapabilityFtp : 0);
  v.flight_sw_version = kFlightSwVersion;
  v.uid = 0x6E6E666300000000ull | config_.sysid;  // "nnfc" and the system id: unique per vehicle on a link
  send(v);
}

void Link::send_protocol_version() {
  msg::ProtocolVersion v;
  v.version = 200;  // MAVLink 2 only: the parser drops MAVLink 1 frames
  v.min_version = 200;
  v.max_version = 200;
  send(v);
}

void Link::send_modes_monitor() {
  msg::AvailableModesMonitor m;
  m.seq = modes_seq_;
  send(m);
}

void Link::send_current_mode() {
  msg::CurrentMode c;
  const ModeEntry* m = mode_by_nav_state(status_.nav_state);
  c.custom_mode = m ? m->custom_mode : 0;
  c.intended_custom_mode = c.custom_mode;
  c.standard_mode = m ? m->standard_mode : enums::mav_standard_mode::kNonStandard;
  send(c);
  last_custom_mode_ = c.custom_mode;
}

// As PX4 reports it: ON_GROUND while the land detector (the commander's) says landed, TAKEOFF and LANDING
// while airborne in the takeoff and land modes (descend reports AUTO.LAND too), IN_AIR otherwise;
// UNDEFINED before the commander's first vehicle_status.
uint8_t Link::landed_state() const {
  namespace ls = enums::mav_landed_state;
  if (status_.timestamp == 0) return ls::kUndefined;
  if (status_.landed) return ls::kOnGround;
  const uint32_t custom = current_custom_mode();
  if (custom == px4::custom_mode(px4::kMainAuto, px4::kAutoTakeoff)) return ls::kTakeoff;
  if (custom == px4::custom_mode(px4::kMainAuto, px4::kAutoLand)) return ls::kLanding;
  return ls::kInAir;
}

void Link::send_extended_sys_state() {
  msg::ExtendedSysState e;
  e.vtol_state = enums::mav_vtol_state::kUndefined;  // not a VTOL (PX4 sends UNDEFINED for multicopters)
  e.landed_state = landed_state();
  send(e);
}

void Link::to_global(float x, float y, float z, int32_t* lat_e7, int32_t* lon_e7, float* amsl) const {
  const double lat = config_.home_lat_deg + (x / kEarthRadius) * 180.0 / kPi;
  const double lon =
      config_.home_lon_deg + (y / (kEarthRadius * cos(config_.home_lat_deg * kPi / 180.0))) * 180.0 / kPi;
  *lat_e7 = static_cast<int32_t>(lrint(lat * 1e7));
  *lon_e7 = static_cast<int32_t>(lrint(lon * 1e7));
  if (amsl) *amsl = config_.home_alt_amsl - z;
}

// The takeoff point (home_position, published by the commander at arming) as PX4 reports it: local
// x/y/z and the same point on the globe; before the first arming the local frame's origin at the fixed
// home (x/y/z 0). q identity, approach 0 (PX4's multicopter values).
void Link::send_home_position() {
  msg::HomePosition h;
  if (home_.timestamp) h.x = home_.x, h.y = home_.y, h.z = home_.z;
  float amsl;
  to_global(h.x, h.y, h.z, &h.latitude, &h.longitude, &amsl);
  h.altitude = static_cast<int32_t>(lrintf(amsl * 1000.f));
  h.q[0] = 1.f;
  h.time_usec = ctx_.clock.now_us();
  send(h);
}

void Link::drain_inboxes() {
  ::nnfc::msg::vehicle_command_ack_s a;
  while (acks_.pop(a)) {
    if (a.source == command_source_) {
      uint8_t sys = 0, comp = 0;
      for (int i = 0; i < pending_count_; ++i) {
        if (pending_[i].command != a.command) continue;
        sys = pending_[i].sysid, comp = pending_[i].compid;
        reply_peer_ = pending_[i].peer;  // the ack and its reason to the requester
        memmove(&pending_[i], &pending_[i + 1], (pending_count_ - i - 1) * sizeof pending_[0]);
        --pending_count_;
        break;
      }
      send_ack(static_cast<uint16_t>(a.command), a.result, sys, comp);
    }
    if (a.result != kResultAccepted) send_statustext(kSeverityWarning, a.reason[0] ? a.reason : "command refused");
    reply_peer_ = 0;
  }
  ::nnfc::msg::mode_status_s s;
  while (mode_statuses_.pop(s)) {
    if (!s.fault || !s.reason[0]) continue;
    char text[96];
    const ModeEntry* m = mode_by_nav_state(s.nav_state);
    core::TextBuilder(text, sizeof text).put(m ? m->name : "mode").put(" fault: ").put(s.reason);
    send_statustext(kSeverityCritical, text);
  }
  // A failsafe the commander took since the last report (a new entry into a mode by failsafe).
  if (status_.failsafe && status_.nav_state_timestamp != failsafe_reported_) {
    failsafe_reported_ = status_.nav_state_timestamp;
    char text[96];
    core::TextBuilder(text, sizeof text)
        .put("Failsafe: ")
        .put(status_.nav_state_name)
        .put(" mode (")
        .put(status_.failsafe_reason)
        .put(")");
    send_statustext(kSeverityCritical, text);
  }
  if (current_custom_mode() != last_custom_mode_) send_current_mode();
  (void)kSeverityNotice;
}

void Link::check_setpoint_loss(uint64_t now) {
  const uint32_t custom = current_custom_mode();
  const bool external = px4::main_mode(custom) == px4::kMainAuto && px4::sub_mode(custom) >= px4::kAutoExternal1;
  // Only for setpoints this link fed to the mode flying now, since it was entered (offboard has its own).
  if (!external || last_setpoint_us_ == 0 || setpoint_nav_state_ != status_.nav_state ||
      last_setpoint_us_ < status_.nav_state_timestamp || loss_param_ < 0)
    return;
  // The vehicle's latest: setpoints on another of its links keep the mode fed.
  uint64_t last = last_setpoint_us_;
  each_link([&](const Link& l) {
    if (l.setpoint_nav_state_ == status_.nav_state && l.last_setpoint_us_ > last) last = l.last_setpoint_us_;
  });
  const float loss_t = ctx_.params.get(loss_param_);
  if (!(loss_t > 0) || static_cast<float>(now - last) * 1e-6f <= loss_t) return;
  each_link([](Link& l) { l.last_setpoint_us_ = 0; });  // one switch for the vehicle, not one per link
  // COM_OBL_RC_ACT (commander_params.h): land, or position mode (PX4's default).
  const int32_t action = loss_action_param_ >= 0 ? ctx_.params.get_int(loss_action_param_) : 0;
  const bool land = commander::offboard_loss_lands(action);
  const ModeEntry* target =
      mode_by_custom(land ? px4::custom_mode(px4::kMainAuto, px4::kAutoLand) : px4::custom_mode(px4::kMainPosctl));
  if (!target) return;
  ::nnfc::msg::vehicle_command_s v{};
  v.timestamp = now;
  v.command = kCmdDoSetMode;
  v.param1 = target->nav_state;
  v.source = kFailoverSource;
  ctx_.topics.vehicle_command.publish(v);
  char text[96];
  core::TextBuilder(text, sizeof text)
      .put("Setpoints over MAVLink lost (COM_OF_LOSS_T): ")
      .put(target->name)
      .put(" mode (COM_OBL_RC_ACT ")
      .put_int(action)
      .put(")");
  each_link([&](Link& l) { l.send_statustext(kSeverityCritical, text); });  // every ground station hears it
}

void Link::send_telemetry(uint64_t now) {
  lpos_sub_.copy(lpos_);
  if (heartbeat_gate_.due(now, 1000000)) send_heartbeat();  // fixed: a ground station's link timeout
  // HOME_POSITION also at once when the commander sets home (at arming); CURRENT_MODE also on every change
  // (drain_inboxes); a ground station asks for AVAILABLE_MODES again when the monitor's seq changes.
  const bool home_set = home_sub_.update(home_);
  for (int s = 0; s < kStreamCount; ++s) {
    const bool due = stream_due(s, now);
    if ((due || (s == kStreamHomePosition && home_set)) && stream_ready(s)) send_stream(s, now);
  }
}

// Whether stream s has anything to say yet (REQUEST_MESSAGE refuses it until then; the streams skip it);
// it also takes the topics send_stream reads.
bool Link::stream_ready(int s) {
  switch (s) {
    case kStreamAttitude:
      att_sub_.copy(att_);
      return att_.timestamp != 0;
    case kStreamLocalPosition:
    case kStreamGlobalPosition:
    case kStreamAltitude:
    case kStreamVfrHud:
      lpos_sub_.copy(lpos_);
      return lpos_.timestamp != 0;
    case kStreamBattery:
      battery_sub_.update(battery_);
      return battery_.timestamp != 0;
    default:
      return true;
  }
}

// One message of stream s, now, once stream_ready(s): for its interval and for REQUEST_MESSAGE alike.
void Link::send_stream(int s, uint64_t now) {
  const uint32_t t_ms = static_cast<uint32_t>(now / 1000);
  // GLOBAL_POSITION_INT, ALTITUDE, VFR_HUD: the local frame placed at the fixed home.
  const auto amsl = [&] { return config_.home_alt_amsl - lpos_.z; };
  const auto above_takeoff = [&] { return home_.timestamp ? home_.z - lpos_.z : -lpos_.z; };
  switch (s) {
    case kStreamSysStatus:
      return send_sys_status();
    case kStreamAttitude: {
      angvel_sub_.copy(angvel_);
      msg::AttitudeQuaternion a;
      a.time_boot_ms = t_ms;
      a.q1 = att_.q[0], a.q2 = att_.q[1], a.q3 = att_.q[2], a.q4 = att_.q[3];
      a.rollspeed = angvel_.xyz[0], a.pitchspeed = angvel_.xyz[1], a.yawspeed = angvel_.xyz[2];
      return send(a);
    }
    case kStreamLocalPosition: {
      msg::LocalPositionNed l;
      l.time_boot_ms = t_ms;
      l.x = lpos_.x, l.y = lpos_.y, l.z = lpos_.z;
      l.vx = lpos_.vx, l.vy = lpos_.vy, l.vz = lpos_.vz;
      return send(l);
    }
    case kStreamGlobalPosition: {
      msg::GlobalPositionInt g;
      to_global(lpos_.x, lpos_.y, lpos_.z, &g.lat, &g.lon);
      g.time_boot_ms = t_ms;
      g.alt = static_cast<int32_t>(lrintf(amsl() * 1000.f));
      g.relative_alt = static_cast<int32_t>(lrintf(above_takeoff() * 1000.f));
      g.vx = static_cast<int16_t>(lrintf(lpos_.vx * 100.f));
      g.vy = static_cast<int16_t>(lrintf(lpos_.vy * 100.f));
      g.vz = static_cast<int16_t>(lrintf(lpos_.vz * 100.f));
      g.hdg = static_cast<uint16_t>(static_cast<uint32_t>(lrintf(heading_deg(lpos_.heading) * 100.f)) % 36000u);
      return send(g);
    }
    case kStreamAltitude: {
      msg::Altitude alt;
      alt.time_usec = now;
      alt.altitude_monotonic = alt.altitude_amsl = amsl();
      alt.altitude_local = -lpos_.z;
      alt.altitude_relative = above_takeoff();
      alt.altitude_terrain = nan_f();
      alt.bottom_clearance = nan_f();
      return send(alt);
    }
    case kStreamActuators:
    case kStreamServoOutput:
      return send_outputs(s == kStreamServoOutput, now);
    case kStreamVfrHud:
      return send_vfr_hud(amsl());
    case kStreamBattery:
      return send_battery_status();
    case kStreamCurrentMode:
      return send_current_mode();
    case kStreamModesMonitor:
      return send_modes_monitor();
    case kStreamExtendedSysState:
      return send_extended_sys_state();
    case kStreamHomePosition:
      return send_home_position();
    default:
      return;
  }
}

void Link::send_sys_status() {
  msg::SysStatus s;
  battery_sub_.update(battery_);
  const bool battery = battery_.timestamp != 0 && battery_.connected;
  s.onboard_control_sensors_present = s.onboard_control_sensors_enabled = s.onboard_control_sensors_health =
      kSensors | (battery ? ss::kSensorBattery : 0);
  // The MAVLink spec's unknowns without a battery: UINT16_MAX mV, -1 cA, -1 %.
  s.voltage_battery = battery ? static_cast<uint16_t>(lrintf(fminf(battery_.voltage_v * 1000.f, 65534.f))) : 0xFFFF;
  s.current_battery = battery ? current_ca(battery_) : -1;
  s.battery_remaining = battery ? remaining_pct(battery_) : -1;
  const ParserStats& ps = parser_.stats();
  const uint32_t total = ps.frames_ok + ps.lost;
  s.drop_rate_comm = static_cast<uint16_t>(total ? (10000ull * ps.lost) / total : 0);
  s.errors_comm = static_cast<uint16_t>(ps.crc_errors > 0xFFFF ? 0xFFFF : ps.crc_errors);
  send(s);
}

// ACTUATOR_OUTPUT_STATUS, or SERVO_OUTPUT_RAW (`servo`): the motors' PWM as PX4 fills both from
// actuator_outputs, stamped with the outputs' time.
void Link::send_outputs(bool servo, uint64_t now) {
  motors_sub_.copy(motors_);
  const uint64_t outputs_us = motors_.timestamp ? motors_.timestamp : now;
  if (!servo) {
    // active = the number of outputs, the values in us.
    msg::ActuatorOutputStatus o;
    o.time_usec = outputs_us;
    o.active = static_cast<uint32_t>(motor_outputs());
    for (int i = 0; i < motor_outputs(); ++i) o.actuator[i] = motor_pwm(i);
    return send(o);
  }
  // PX4's SERVO_OUTPUT_RAW_0, port 0 (MAIN); outputs past the motors 0 (unused). time_usec is 32 bits
  // here: it wraps as PX4's does.
  msg::ServoOutputRaw o;
  o.time_usec = static_cast<uint32_t>(outputs_us);
  uint16_t pwm[16] = {};
  for (int i = 0; i < motor_outputs(); ++i) pwm[i] = motor_pwm(i);
  o.servo1_raw = pwm[0], o.servo2_raw = pwm[1], o.servo3_raw = pwm[2], o.servo4_raw = pwm[3];
  o.servo5_raw = pwm[4], o.servo6_raw = pwm[5], o.servo7_raw = pwm[6], o.servo8_raw = pwm[7];
  o.servo9_raw = pwm[8], o.servo10_raw = pwm[9], o.servo11_raw = pwm[10], o.servo12_raw = pwm[11];
  o.servo13_raw = pwm[12], o.servo14_raw = pwm[13], o.servo15_raw = pwm[14], o.servo16_raw = pwm[15];
  o.port = 0;
  send(o);
}

// As PX4 fills it: no airspeed sensor (NaN), horizontal ground speed, heading in whole degrees 0..359,
// throttle = 100 x |thrust setpoint| while armed (0 disarmed), altitude AMSL, climb = -vz.
void Link::send_vfr_hud(float amsl) {
  msg::VfrHud h;
  h.airspeed = nan_f();
  h.groundspeed = sqrtf(lpos_.vx * lpos_.vx + lpos_.vy * lpos_.vy);
  h.heading = static_cast<int16_t>(static_cast<int>(heading_deg(lpos_.heading)) % 360);  // whole, truncated as PX4
  const bool armed = status_.arming_state == ::nnfc::msg::vehicle_status_s::kArmingStateArmed;
  ::nnfc::msg::vehicle_thrust_setpoint_s thrust{};
  thrust_sub_.copy(thrust);
  const float t = sqrtf(thrust.xyz[0] * thrust.xyz[0] + thrust.xyz[1] * thrust.xyz[1] + thrust.xyz[2] * thrust.xyz[2]);
  h.throttle = armed && isfinite(t) ? static_cast<uint16_t>(fminf(100.f * t, 65535.f)) : 0;
  h.alt = amsl;
  h.climb = -lpos_.vz;
  send(h);
}

int Link::motor_outputs() const {
  return ctx_.airframe.num_motors < ::nnfc::msg::actuator_motors_s::kMaxMotors
             ? ctx_.airframe.num_motors
             : ::nnfc::msg::actuator_motors_s::kMaxMotors;
}

uint16_t Link::motor_pwm(int i) const {
  const bool armed = status_.arming_state == ::nnfc::msg::vehicle_status_s::kArmingStateArmed;
  const float c = motors_.control[i];
  if (!armed || motors_.timestamp == 0 || !isfinite(c)) return config_.pwm_disarmed;  // NaN: stopped
  const float u = c < 0 ? 0.f : c > 1 ? 1.f : c;
  return static_cast<uint16_t>(lrintf(config_.pwm_min + u * (config_.pwm_max - config_.pwm_min)));
}

// BATTERY_STATUS as PX4 fills it, from battery_status (the SITL board's battery model), once
// stream_ready took it: never while none was published (a board without a battery sensor; SYS_STATUS
// then says unknown).
void Link::send_battery_status() {
  const bool on = battery_.connected;
  msg::BatteryStatus b;
  b.id = 0;
  b.battery_function = enums::mav_battery_function::kAll;
  b.type = enums::mav_battery_type::kLipo;
  b.current_consumed = on ? static_cast<int32_t>(lrintf(battery_.discharged_mah)) : -1;
  b.energy_consumed = -1;  // not estimated (as PX4)
  b.temperature = 0x7FFF;  // INT16_MAX: unknown
  b.current_battery = on ? current_ca(battery_) : -1;
  b.battery_remaining = on ? remaining_pct(battery_) : -1;
  for (int i = 0; i < 10; ++i) b.voltages[i] = 0xFFFF;  // unused cells; the extension's 0
  const int cells = battery_.cell_count < ::nnfc::msg::battery_status_s::kMaxCells
                        ? battery_.cell_count
                        : ::nnfc::msg::battery_status_s::kMaxCells;
  for (int i = 0; on && i < cells; ++i) {
    const uint16_t mv = static_cast<uint16_t>(lrintf(fminf(battery_.voltage_cell_v[i] * 1000.f, 65534.f)));
    if (i < 10)
      b.voltages[i] = mv;
    else
      b.voltages_ext[i - 10] = mv;
  }
  namespace cs = enums::mav_battery_charge_state;
  using W = ::nnfc::msg::battery_status_s;
  b.charge_state = battery_.warning == W::kWarningNone       ? cs::kOk
                   : battery_.warning == W::kWarningLow      ? cs::kLow
                   : battery_.warning == W::kWarningCritical ? cs::kCritical
                                                             : cs::kEmergency;
  b.time_remaining = 0;  // not estimated (MAVLink: 0 unsupported)
  send(b);
}

}  // namespace nnfc::mavlink
