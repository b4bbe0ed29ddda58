#include "modules/setpoint_square/setpoint_square.h"

#include <math.h>

namespace nnfc::setpoint_square {

namespace {
using core::ParamType;
inline constexpr core::ParamDef kParams[] = {
    {"NN_TEST_DIST", ParamType::Float, 0.7f, 0.f, 10.f, "m", "half side of the test square"},
    {"NN_TEST_TIME", ParamType::Float, 5.f, 0.1f, 60.f, "s", "time at each setpoint"},
    {"NN_TEST_CLK", ParamType::Int32, 1.f, 0.f, 1.f, "", "1: corners (d,d) (d,-d) (-d,-d) (-d,d); 0: reverse"},
    {"NN_TEST_ALT", ParamType::Float, 1.f, 0.f, 100.f, "m", "altitude of the square (z = -alt NED)"},
};
float param(const core::Params& p, const char* n) { return p.get(p.find(n)); }
}  // namespace

void square_setpoint(float t, float d, float period, float alt, bool clockwise, float pos[3], int* segment_out) {
  static const float kCorners[4][2] = {{1, 1}, {1, -1}, {-1, -1}, {-1, 1}};
  int seg = t < 0 ? 0 : static_cast<int>(floorf(t / period));
  if (seg > 5) seg = 5;
  pos[0] = pos[1] = 0.f;
  pos[2] = -alt;
  if (seg >= 1 && seg <= 4) {
    int k = clockwise ? seg - 1 : 4 - seg;
    pos[0] = kCorners[k][0] * d;
    pos[1] = kCorners[k][1] * d;
  }
  if (segment_out) *segment_out = seg;
}

void SetpointSquare::Inbox::on_publish() {
  const auto& c = owner->ctx_.topics.vehicle_command.latest();
  if (c.command != msg::vehicle_command_s::kMissionStart) return;
  cmd = c;
  start_requested = true;
  owner->schedule();
}

bool SetpointSquare::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  inbox_.owner = this;
  mode_sub_.subscribe(ctx_.topics.vehicle_control_mode);
  return ctx_.topics.vehicle_command.register_callback(inbox_) && trigger_on(ctx_.topics.vehicle_angular_velocity);
}

void SetpointSquare::run() {
  const uint64_t now = ctx_.clock.now_us();
  if (inbox_.start_requested) {
    inbox_.start_requested = false;
    running_ = true;
    finished_ = false;
    start_ = now;
    next_publish_ = now;
    msg::vehicle_command_ack_s a{};
    a.timestamp = now;
    a.command = inbox_.cmd.command;
    a.result = msg::vehicle_command_ack_s::kAccepted;
    a.source = inbox_.cmd.source;
    ctx_.topics.vehicle_command_ack.publish(a);
  }
  if (!running_) return;
  const core::Params& p = ctx_.params;
  const float period = param(p, "NN_TEST_TIME");
  if (now >= next_publish_) {
    // Fixed 10 Hz grid from the start (k * 100 ms), whatever the trigger's phase.
    const uint64_t k = (now - start_) / kIntervalUs;
    next_publish_ = start_ + (k + 1) * kIntervalUs;
    const float t = (k * kIntervalUs) * 1e-6f;
    msg::trajectory_setpoint_s sp{};
    int seg = 0;
    square_setpoint(t, param(p, "NN_TEST_DIST"), period, param(p, "NN_TEST_ALT"), p.get_int(p.find("NN_TEST_CLK")) != 0,
                    sp.position, &seg);
    for (int i = 0; i < 3; ++i) sp.velocity[i] = sp.acceleration[i] = sp.jerk[i] = NAN;
    sp.yaw = 0.f;
    sp.yawspeed = NAN;
    sp.timestamp = now;
    if (t >= 6.f * period) finished_ = true;
    msg::vehicle_control_mode_s mode{};
    mode_sub_.copy(mode);
    if (mode.flag_external_setpoint) ctx_.topics.trajectory_setpoint.publish(sp);
    msg::mission_status_s st{};
    st.timestamp = now;
    st.start_time = start_;
    st.elapsed = (now - start_) * 1e-6f;
    st.segment = static_cast<uint8_t>(seg);
    st.running = !finished_;
    st.finished = finished_;
    ctx_.topics.mission_status.publish(st);
  }
}

}  // namespace nnfc::setpoint_square
