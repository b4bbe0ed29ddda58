#include "modules/setpoint_square/setpoint_square.h"

#include <math.h>

namespace nnfc::setpoint_square {

namespace {
using core::ParamType;
inline constexpr core::ParamDef kParams[] = {
    {"NN_TEST_DIST", ParamType::Float, 0.7f, 0.f, 10.f, "m", NNFC_PARAM_TEXT("half side of the test square")},
    {"NN_TEST_TIME", ParamType::Float, 5.f, 0.1f, 60.f, "s", NNFC_PARAM_TEXT("time at each setpoint")},
    {"NN_TEST_CLK", ParamType::Int32, 1.f, 0.f, 1.f, "",
     NNFC_PARAM_TEXT("1: corners (d,d) (d,-d) (-d,-d) (-d,d); 0: reverse")},
    {"NN_TEST_ALT", ParamType::Float, 1.f, 0.f, 100.f, "m", NNFC_PARAM_TEXT("altitude of the square (z = -alt NED)")},
    {"NN_TEST_YAW", ParamType::Float, 0.f, -180.f, 180.f, "deg",
     NNFC_PARAM_TEXT("heading of the mission's setpoints (NED, 0 north)")},
    {"NN_TEST_SHAPE", ParamType::Int32, 0.f, 0.f, 1.f, "", NNFC_PARAM_TEXT("0: the square; 1: a figure-eight")},
    {"NN_F8_X", ParamType::Float, 1.5f, 0.f, 10.f, "m", NNFC_PARAM_TEXT("figure-eight: x amplitude (x = X sin(wt))")},
    {"NN_F8_Y", ParamType::Float, 0.75f, 0.f, 10.f, "m", NNFC_PARAM_TEXT("figure-eight: y amplitude (y = Y sin(2wt))")},
    {"NN_F8_PERIOD", ParamType::Float, 6.7f, 1.f, 120.f, "s", NNFC_PARAM_TEXT("figure-eight: time of one loop")},
    {"NN_F8_LOOPS", ParamType::Int32, 2.f, 1.f, 20.f, "", NNFC_PARAM_TEXT("figure-eight: loops flown")},
};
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

float Mission::segment_end(int seg) const {
  if (shape == kFigureEight) return seg == 0 ? period : (seg == 1 ? period + f8_loops * f8_period : duration());
  return (seg + 1) * period;
}

bool MissionParams::resolve(const core::Params& p) {
  static_assert(sizeof kParams / sizeof kParams[0] == kCount, "read() takes kParams by position");
  for (int i = 0; i < kCount; ++i)
    if ((index_[i] = p.find(kParams[i].name)) < 0) return false;
  return true;
}

void MissionParams::read(const core::Params& p, Mission* m) const {
  const auto v = [&](int i) { return p.get(index_[i]); };
  // kParams order.
  m->d = v(0);
  m->period = v(1);
  m->clockwise = p.get_int(index_[2]) != 0;
  m->altitude = v(3);
  m->yaw = v(4) * 0.01745329252f;
  m->shape = p.get_int(index_[5]);
  m->f8_x = v(6);
  m->f8_y = v(7);
  m->f8_period = v(8);
  m->f8_loops = p.get_int(index_[9]);
}

bool mission_from_params(const core::Params& p, Mission* m) {
  MissionParams mp;
  if (!mp.resolve(p)) return false;
  mp.read(p, m);
  return true;
}

int mission_setpoint(const Mission& m, float t, float pos[3], float vel[3], float acc[3]) {
  for (int i = 0; i < 3; ++i) vel[i] = acc[i] = NAN;
  if (m.shape != Mission::kFigureEight) {
    int seg = 0;
    square_setpoint(t, m.d, m.period, m.altitude, m.clockwise, pos, &seg);
    return seg;
  }
  pos[0] = pos[1] = 0.f;
  pos[2] = -m.altitude;
  for (int i = 0; i < 3; ++i) vel[i] = acc[i] = 0.f;
  const float loops_end = m.period + m.f8_loops * m.f8_period;
  if (t < m.period) return 0;
  if (t >= loops_end) return 2;
  const float w = 2.f * 3.14159265f / m.f8_period, tau = t - m.period;
  pos[0] = m.f8_x * sinf(w * tau);
  pos[1] = m.f8_y * sinf(2.f * w * tau);
  vel[0] = m.f8_x * w * cosf(w * tau);
  vel[1] = 2.f * m.f8_y * w * cosf(2.f * w * tau);
  acc[0] = -m.f8_x * w * w * sinf(w * tau);
  acc[1] = -4.f * m.f8_y * w * w * sinf(2.f * w * tau);
  return 1;
}

void SetpointSquare::Inbox::on_publish() {
  const auto& c = owner->ctx_.topics.vehicle_command.latest();
  if (c.command != msg::vehicle_command_s::kMissionStart) return;
  cmd = c;
  start_requested = true;
  owner->schedule();
}

bool SetpointSquare::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok || !params_.resolve(ctx_.params)) return false;
  params_.read(ctx_.params, &mission_);
  param_generation_ = ctx_.params.generation();
  inbox_.owner = this;
  mode_sub_.subscribe(ctx_.topics.vehicle_control_mode);
  return ctx_.topics.vehicle_command.register_callback(inbox_) && trigger_on(ctx_.topics.vehicle_angular_velocity);
}

void SetpointSquare::run() {
  const uint64_t now = ctx_.clock.now_us();
  // Names resolved at init; values read again only when the store changes.
  if (ctx_.params.generation() != param_generation_) {
    param_generation_ = ctx_.params.generation();
    params_.read(ctx_.params, &mission_);
  }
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
  const Mission& mission = mission_;
  const uint64_t interval = mission.interval_us();
  if (now >= next_publish_) {
    // Fixed grid from the start (k * interval), whatever the trigger's phase.
    const uint64_t k = (now - start_) / interval;
    next_publish_ = start_ + (k + 1) * interval;
    const float t = (k * interval) * 1e-6f;
    msg::trajectory_setpoint_s sp{};
    const int seg = mission_setpoint(mission, t, sp.position, sp.velocity, sp.acceleration);
    for (int i = 0; i < 3; ++i) sp.jerk[i] = NAN;
    sp.yaw = mission.yaw;
    sp.yawspeed = NAN;
    sp.timestamp = now;
    if (t >= mission.duration()) finished_ = true;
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
