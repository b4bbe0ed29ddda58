#include "modules/mavlink/hil.h"

#include <math.h>
#include <string.h>

#include "modules/mavlink/command_int.h"
#include "modules/mavlink/statustext.h"

namespace nnfc::mavlink {

bool HilPort::poll(HilEvent* e) {
  uint8_t byte;
  bool done = false;
  // One byte at a time: the bytes behind a completed event stay in the stream for the next poll.
  while (!done && stream_.read(&byte, 1) == 1) {
    parser_.push(byte, [&](const Frame& f) {
      if (!done) done = handle(f, e);
    });
  }
  return done;
}

bool HilPort::handle(const Frame& f, HilEvent* e) {
  if (f.is<msg::HilSensor>()) {
    const msg::HilSensor s = f.as<msg::HilSensor>();
    ++stats_.sensors_in;
    *e = pending_;
    pending_.odometry = false;
    e->kind = HilEvent::kSensor;
    e->time_usec = s.time_usec;
    const uint32_t imu = kHilFieldsAccel | kHilFieldsGyro;
    e->imu = (s.fields_updated & imu) == imu;
    e->accel[0] = s.xacc, e->accel[1] = s.yacc, e->accel[2] = s.zacc;
    e->gyro[0] = s.xgyro, e->gyro[1] = s.ygyro, e->gyro[2] = s.zgyro;
    return true;
  }
  if (f.is<msg::Odometry>()) {
    const msg::Odometry o = f.as<msg::Odometry>();
    ++stats_.odometry_in;
    pending_.odometry = true;
    pending_.odometry_time_usec = o.time_usec;
    pending_.position[0] = o.x, pending_.position[1] = o.y, pending_.position[2] = o.z;
    pending_.velocity[0] = o.vx, pending_.velocity[1] = o.vy, pending_.velocity[2] = o.vz;
    for (int k = 0; k < 4; ++k) pending_.q[k] = o.q[k];
    return false;
  }
  if (f.is<msg::FileTransferProtocol>()) {
    const msg::FileTransferProtocol q = f.as<msg::FileTransferProtocol>();
    ++stats_.ftp_in;
    msg::FileTransferProtocol r;
    r.target_system = f.sysid;
    r.target_component = f.compid;
    uint8_t severity = kMavSeverityWarning;
    char why[96];
    uploads_.handle_ftp(q.payload, r.payload, &severity, why, sizeof why);
    if (why[0]) send_statustext(severity, why);
    send(r);
    return false;
  }
  if (f.is<msg::CommandLong>()) return handle_command(f, f.as<msg::CommandLong>(), e);
  if (f.is<msg::CommandInt>()) {
    // As the link: COMMAND_INT becomes the COMMAND_LONG it stands for (command_int.h).
    msg::CommandLong c;
    const char* why = nullptr;
    if (command_long_from_int(f.as<msg::CommandInt>(), home_alt_amsl_, &c, &why)) return handle_command(f, c, e);
    ++stats_.commands_in;
    HilEvent refused;
    refused.command = f.as<msg::CommandInt>().command;
    refused.source_sysid = f.sysid, refused.source_compid = f.compid;
    send_statustext(kMavSeverityWarning, why);
    send_ack(refused, kMavResultDenied);
    return false;
  }
  if (f.is<msg::ParamSet>()) {
    const msg::ParamSet s = f.as<msg::ParamSet>();
    ++stats_.params_in;
    e->kind = HilEvent::kParamSet;
    for (int k = 0; k < 16; ++k) e->param_id[k] = s.param_id[k];
    e->param_id[16] = 0;
    e->param_value = s.param_value;
    return true;
  }
  ++stats_.ignored_in;
  return false;
}

bool HilPort::handle_command(const Frame& f, const msg::CommandLong& c, HilEvent* e) {
  ++stats_.commands_in;
  if (c.command == kCmdSwitchPolicy) {
    HilEvent s;
    s.command = kCmdSwitchPolicy;
    s.source_sysid = f.sysid, s.source_compid = f.compid;
    uint8_t severity = kMavSeverityWarning;
    char why[160];
    const uint8_t result = uploads_.switch_policy(&severity, why, sizeof why);
    ++(result == kMavResultAccepted ? stats_.policy_switches : stats_.policy_refusals);
    send_statustext(severity, why);
    send_ack(s, result);
    return false;
  }
  e->kind = HilEvent::kCommand;
  e->command = c.command;
  const float p[7] = {c.param1, c.param2, c.param3, c.param4, c.param5, c.param6, c.param7};
  for (int k = 0; k < 7; ++k) e->param[k] = p[k];
  e->source_sysid = f.sysid, e->source_compid = f.compid;
  return true;
}

template <class M>
void HilPort::send(const M& m) {
  uint8_t buf[kMaxFrameLength];
  const size_t n = sender_.send(m, buf, sizeof buf);
  if (n == 0) return;
  ++stats_.frames_out;
  if (stream_.write(buf, n) != n) ++stats_.write_short;
}

void HilPort::send_actuators(uint64_t time_usec, const float* motors, int count, bool published, bool armed,
                             uint8_t nav_state) {
  msg::HilActuatorControls a;
  a.time_usec = time_usec;
  for (int k = 0; k < count && k < 16; ++k) a.controls[k] = motors[k];
  a.flags = kHilFlagLockstep | (published ? kHilFlagMotorsPublished : 0) |
            (static_cast<uint64_t>(nav_state) << kHilNavStateShift);
  a.mode = kMavModeFlagHilEnabled | (armed ? kMavModeFlagSafetyArmed : 0);
  send(a);
}

void HilPort::send_ack(const HilEvent& command, uint8_t result) {
  msg::CommandAck a;
  a.command = command.command;
  a.result = result;
  a.target_system = command.source_sysid;
  a.target_component = command.source_compid;
  send(a);
}

void HilPort::send_statustext(uint8_t severity, const char* text) {
  send_statustext_chunks(severity, text, &statustext_id_, [&](const msg::Statustext& s) { send(s); });
}

void HilPort::send_param(const char* id, float value, bool accepted) {
  msg::ParamValue v;
  for (int k = 0; k < 16 && id[k]; ++k) v.param_id[k] = id[k];
  v.param_value = accepted ? value : NAN;
  v.param_index = accepted ? 0 : 0xFFFF;
  v.param_type = 9;  // MAV_PARAM_TYPE_REAL32
  send(v);
}

}  // namespace nnfc::mavlink
