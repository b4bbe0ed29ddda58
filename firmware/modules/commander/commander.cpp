#include "modules/commander/commander.h"

#include <math.h>
#include <string.h>

#include "core/math.h"
#include "core/text_builder.h"
#include "modules/commander/commander_params.h"

namespace nnfc::commander {

using msg::vehicle_command_ack_s;
using msg::vehicle_command_s;

void Commander::CommandInbox::on_publish() {
  // Copy every command as it is published (none is lost when several come before the commander runs).
  if (count == kSize) {
    ++dropped;
    return;
  }
  ring[(head + count) % kSize] = owner->ctx_.topics.vehicle_command.latest();
  ++count;
  owner->schedule();
}

void Commander::StatusInbox::on_publish() {
  const msg::mode_status_s& s = owner->ctx_.topics.mode_status.latest();
  for (int i = 0; i < owner->external_count_; ++i)
    if (owner->external_id_[i] == s.nav_state) owner->external_[i].set_status(s);
}

Commander::Commander(core::Context& ctx) : core::WorkItem(ctx.queue), ctx_(ctx) {
  inbox_.owner = this;
  status_inbox_.owner = this;
}

void Commander::update_params() {
  const core::Params& p = ctx_.params;
  param_generation_ = p.generation();
  const auto v = [&](int i) { return p.get(param_index_[i]); };
  // kParams order.
  settings_.disarm_land = v(0);
  settings_.disarm_preflight = v(1);
  settings_.offboard_loss_t = v(2);
  settings_.takeoff_altitude = v(3);
  settings_.takeoff_speed = v(4);
  settings_.land_speed = v(5);
  settings_.pos_fs_delay = v(6);
  settings_.offboard_loss_action = p.get_int(param_index_[7]);
}

bool Commander::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  static_assert(sizeof kParams / sizeof kParams[0] == 8, "update_params() reads kParams by position");
  // Names resolved once; values read again only when the store changes.
  for (size_t i = 0; i < sizeof kParams / sizeof kParams[0]; ++i) param_index_[i] = ctx_.params.find(kParams[i].name);
  update_params();
  if (register_mode(position_mode_) != kPositionMode || register_mode(takeoff_mode_) != kTakeoffMode ||
      register_mode(land_mode_) != kLandMode || register_mode(offboard_mode_) != kOffboardMode ||
      register_mode(descend_mode_) != kDescendMode)
    return false;
  auto& t = ctx_.topics;
  lpos_sub_.subscribe(t.vehicle_local_position);
  att_sub_.subscribe(t.vehicle_attitude);
  angvel_sub_.subscribe(t.vehicle_angular_velocity);
  traj_sub_.subscribe(t.trajectory_setpoint);
  thrust_sub_.subscribe(t.vehicle_thrust_setpoint);
  float total = 0;
  for (int j = 0; j < ctx_.airframe.num_motors; ++j)
    total += ctx_.airframe.motors[j].max_thrust * -ctx_.airframe.motors[j].axis[2];
  if (total > 0) hover_thrust_ = ctx_.airframe.mass * core::kGravity / total;
  return t.vehicle_command.register_callback(inbox_) && t.mode_status.register_callback(status_inbox_) &&
         trigger_on(t.vehicle_angular_velocity);
}

int Commander::register_mode(FlightMode& mode) {
  if (mode_count_ >= kMaxModes || mode_id(mode.name()) >= 0 || strlen(mode.name()) > 15) return -1;
  modes_[mode_count_] = &mode;
  return mode_count_++;
}

int Commander::register_external_mode(const char* name, const ModeFlags& flags) {
  if (external_count_ >= kMaxExternalModes || mode_id(name) >= 0) return -1;
  ExternalMode& m = external_[external_count_];
  if (!m.init(name, flags)) return -1;
  const int id = register_mode(m);
  if (id < 0) return -1;
  external_id_[external_count_++] = id;
  return id;
}

int Commander::mode_id(const char* name) const {
  for (int i = 0; i < mode_count_; ++i)
    if (strcmp(modes_[i]->name(), name) == 0) return i;
  return -1;
}

void Commander::fill_inputs(ModeInputs& in, uint64_t now) {
  lpos_sub_.copy(lpos_);
  att_sub_.copy(att_);
  angvel_sub_.copy(angvel_);
  traj_sub_.copy(traj_);
  in.now = now;
  in.entered_at = mode_time_;
  in.armed = armed_;
  in.landed = landed_;
  in.local_position = &lpos_;
  in.attitude = &att_;
  in.angular_velocity = &angvel_;
  const bool lpos_recent = lpos_.timestamp && now - lpos_.timestamp <= msg::vehicle_local_position_s::kStaleAfterUs;
  in.local_position_fresh = lpos_recent && lpos_.xy_valid && lpos_.z_valid;
  in.vertical_velocity_fresh = lpos_recent && lpos_.v_z_valid;
  in.attitude_fresh = att_.timestamp && now - att_.timestamp <= msg::vehicle_attitude_s::kStaleAfterUs;
  in.angular_velocity_fresh =
      angvel_.timestamp && now - angvel_.timestamp <= msg::vehicle_angular_velocity_s::kStaleAfterUs;
  in.setpoint = &traj_;
  in.setpoint_recent = traj_.timestamp && now - traj_.timestamp < 200000;
  for (int i = 0; i < 3; ++i) in.home[i] = home_[i];
  in.takeoff_altitude = takeoff_alt_;
  in.params = &ctx_.params;
  in.hover_thrust = hover_thrust_;
}

const char* Commander::prearm_check() {
  ModeInputs in;
  fill_inputs(in, ctx_.clock.now_us());
  if (!in.angular_velocity_fresh) return "angular velocity missing or stale (> 10 ms)";
  if (!in.attitude_fresh) return "attitude estimate missing or stale (> 50 ms)";
  if (!in.local_position_fresh) return "local position missing, invalid or stale (> 100 ms)";
  const FlightMode& m = *modes_[current_];
  if (!m.flags().allow_arming) return "the selected mode cannot be armed in";
  return m.entry_check(in);
}

const char* Commander::switch_mode(int id, bool failsafe, const char* reason) {
  if (id < 0 || id >= mode_count_) return "unknown flight mode";
  const uint64_t now = ctx_.clock.now_us();
  ModeInputs in;
  fill_inputs(in, now);
  FlightMode& m = *modes_[id];
  if (armed_) {
    if (m.flags().needs_position && !in.local_position_fresh) return "local position missing, invalid or stale";
    if (const char* why = m.entry_check(in)) return why;
  } else if (!m.flags().allow_arming) {
    return "mode needs an armed, flying vehicle";
  }
  if (id != current_ || failsafe) {
    descending_for_position_ = false;
    modes_[current_]->on_exit();
    current_ = id;
    mode_time_ = now;
    in.entered_at = now;
    if (armed_) m.on_enter(in);
    setpoint_gate_.reset();
  }
  failsafe_ = failsafe;
  if (failsafe) core::TextBuilder(failsafe_reason_, sizeof failsafe_reason_).put(reason ? reason : "");
  status_dirty_ = true;
  return nullptr;
}

void Commander::ack(const vehicle_command_s& cmd, uint8_t result, const char* reason) {
  vehicle_command_ack_s a{};
  a.timestamp = ctx_.clock.now_us();
  a.command = cmd.command;
  a.result = result;
  a.source = cmd.source;
  core::TextBuilder(a.reason, sizeof a.reason).put(reason ? reason : "");
  ctx_.topics.vehicle_command_ack.publish(a);
}

void Commander::disarm(uint64_t) {
  armed_ = false;
  descending_for_position_ = false;
  armed_time_ = 0;
  landed_ = true;
  took_off_ = false;
  status_dirty_ = true;
}

void Commander::handle(const vehicle_command_s& cmd) {
  const uint64_t now = ctx_.clock.now_us();
  switch (cmd.command) {
    case vehicle_command_s::kComponentArmDisarm: {
      if (cmd.param1 > 0.5f) {
        if (armed_) return ack(cmd, vehicle_command_ack_s::kAccepted, nullptr);
        if (const char* why = prearm_check()) return ack(cmd, vehicle_command_ack_s::kDenied, why);
        armed_ = true;
        armed_time_ = now;
        landed_ = true;
        took_off_ = false;
        home_[0] = lpos_.x, home_[1] = lpos_.y, home_[2] = lpos_.z;
        {
          msg::home_position_s h{};
          h.timestamp = now;
          h.x = home_[0], h.y = home_[1], h.z = home_[2];
          ctx_.topics.home_position.publish(h);
        }
        failsafe_ = false;
        failsafe_reason_[0] = '\0';
        switch_mode(current_, false, nullptr);
        ModeInputs in;
        fill_inputs(in, now);
        mode_time_ = now;
        in.entered_at = now;
        modes_[current_]->on_enter(in);
        status_dirty_ = true;
        return ack(cmd, vehicle_command_ack_s::kAccepted, nullptr);
      }
      if (!armed_) return ack(cmd, vehicle_command_ack_s::kAccepted, nullptr);
      if (!landed_ && cmd.param2 != vehicle_command_s::kForceMagic)
        return ack(cmd, vehicle_command_ack_s::kDenied, "not landed (land first, or force with param2 = 21196)");
      disarm(now);
      return ack(cmd, vehicle_command_ack_s::kAccepted, nullptr);
    }
    case vehicle_command_s::kNavTakeoff: {
      if (!armed_) return ack(cmd, vehicle_command_ack_s::kDenied, "not armed");
      float alt = isfinite(cmd.param7) && cmd.param7 > 0 ? cmd.param7 : settings_.takeoff_altitude;
      takeoff_alt_ = alt;
      const char* why = switch_mode(kTakeoffMode, false, nullptr);
      return ack(cmd, why ? vehicle_command_ack_s::kDenied : vehicle_command_ack_s::kAccepted, why);
    }
    case vehicle_command_s::kNavLand: {
      if (!armed_) return ack(cmd, vehicle_command_ack_s::kDenied, "not armed");
      const char* why = switch_mode(kLandMode, false, nullptr);
      return ack(cmd, why ? vehicle_command_ack_s::kDenied : vehicle_command_ack_s::kAccepted, why);
    }
    case vehicle_command_s::kDoSetMode: {
      if (!isfinite(cmd.param1) || cmd.param1 < 0 || cmd.param1 >= mode_count_ || cmd.param1 != floorf(cmd.param1))
        return ack(cmd, vehicle_command_ack_s::kDenied, "unknown flight mode id");
      const char* why = switch_mode(static_cast<int>(cmd.param1), false, nullptr);
      return ack(cmd, why ? vehicle_command_ack_s::kDenied : vehicle_command_ack_s::kAccepted, why);
    }
    default:
      return;  // not the commander's (e.g. MISSION_START is the mission module's)
  }
}

void Commander::update_land_detector(uint64_t now) {
  if (!armed_) {
    landed_ = true;
    return;
  }
  const float alt = home_[2] - lpos_.z;
  // Without a horizontal velocity (descend after the position was lost) stillness is judged vertically.
  const float speed_xy = lpos_.v_xy_valid ? sqrtf(lpos_.vx * lpos_.vx + lpos_.vy * lpos_.vy) : 0.f;
  if (landed_) {
    // Only on a real estimate: a dead-reckoned vz (descend without position) drifts.
    if (lpos_.z_valid && (alt > 0.15f || (lpos_.v_z_valid && lpos_.vz < -0.5f))) {
      landed_ = false;
      took_off_ = true;
      landed_candidate_since_ = 0;
      status_dirty_ = true;
    }
    return;
  }
  // Airborne -> landed: still, and the classical stack asks for clearly less than hover thrust.
  const bool classical = modes_[current_]->flags().control_allocation;
  msg::vehicle_thrust_setpoint_s th{};
  thrust_sub_.copy(th);
  const bool low_thrust = classical && -th.xyz[2] < 0.6f * hover_thrust_;
  // Without a vertical velocity (descend after its dead reckoning ran out) low thrust decides alone.
  const bool still = (!lpos_.v_z_valid || fabsf(lpos_.vz) < 0.15f) && speed_xy < 0.25f;
  if (low_thrust && still) {
    if (!landed_candidate_since_) landed_candidate_since_ = now;
    if (now - landed_candidate_since_ > 400000) {
      landed_ = true;
      landed_since_ = now;
      status_dirty_ = true;
    }
  } else {
    landed_candidate_since_ = 0;
  }
}

void Commander::publish_status(uint64_t now) {
  msg::vehicle_control_mode_s cm{};
  cm.timestamp = now;
  ModeFlags f = modes_[current_]->flags();
  cm.nav_state = static_cast<uint8_t>(current_);
  cm.flag_armed = armed_;
  cm.flag_control_position_enabled = f.control_position;
  cm.flag_control_velocity_enabled = f.control_velocity;
  cm.flag_control_attitude_enabled = f.control_attitude;
  cm.flag_control_rates_enabled = f.control_rates;
  cm.flag_control_allocation_enabled = f.control_allocation;
  cm.flag_external_setpoint = f.external_setpoint;
  ctx_.topics.vehicle_control_mode.publish(cm);

  msg::vehicle_status_s s{};
  s.timestamp = now;
  s.armed_time = armed_time_;
  s.nav_state_timestamp = mode_time_;
  s.arming_state = armed_ ? msg::vehicle_status_s::kArmingStateArmed : msg::vehicle_status_s::kArmingStateDisarmed;
  s.nav_state = static_cast<uint8_t>(current_);
  s.failsafe = failsafe_;
  s.pre_flight_checks_pass = armed_ || prearm_check() == nullptr;
  s.landed = landed_;
  core::TextBuilder(s.nav_state_name, sizeof s.nav_state_name).put(modes_[current_]->name());
  core::TextBuilder(s.failsafe_reason, sizeof s.failsafe_reason).put(failsafe_reason_);
  ctx_.topics.vehicle_status.publish(s);
  status_dirty_ = false;
}

void Commander::run() {
  const uint64_t now = ctx_.clock.now_us();
  if (ctx_.params.generation() != param_generation_) update_params();
  while (inbox_.count > 0) {
    msg::vehicle_command_s cmd = inbox_.ring[inbox_.head];
    inbox_.head = (inbox_.head + 1) % CommandInbox::kSize;
    --inbox_.count;
    handle(cmd);
  }
  ModeInputs in;
  fill_inputs(in, now);
  update_land_detector(now);
  in.landed = landed_;

  // A classical mode rides through a short gap of the estimate (COM_POS_FS_DELAY: a motion-capture
  // dropout); the neural module faults on a stale estimate at once (its failsafe goes the same way).
  if (!position_changed_at_ || in.local_position_fresh != position_was_fresh_) {
    position_changed_at_ = now;
    position_was_fresh_ = in.local_position_fresh;
  }
  const uint64_t position_for = now - position_changed_at_;  // us fresh, or stale, as it is now
  const bool position_lost = !in.local_position_fresh && position_for * 1e-6f >= settings_.pos_fs_delay;
  if (armed_ && modes_[current_]->flags().needs_position && position_lost) {
    // No mode that flies on position can go on: descend on attitude and vertical velocity.
    switch_mode(kDescendMode, true, "local position lost");
    descending_for_position_ = true;
    fill_inputs(in, now);
  }
  // The estimate back (fresh for kPositionBackUs) in the air: hold there in position mode.
  if (armed_ && current_ == kDescendMode && descending_for_position_ && !landed_ && in.local_position_fresh &&
      position_for >= kPositionBackUs) {
    switch_mode(kPositionMode, true, "local position back: holding");
    fill_inputs(in, now);
  }
  if (armed_) {
    ModeOutput out;
    modes_[current_]->update(in, out);
    if (out.failsafe_reason) {
      // Offboard's setpoints lost: COM_OBL_RC_ACT's mode first (position or land); any other failsafe: position.
      const bool land_first = current_ == kOffboardMode && offboard_loss_lands(settings_.offboard_loss_action);
      if ((land_first || switch_mode(kPositionMode, true, out.failsafe_reason)) &&
          switch_mode(kLandMode, true, out.failsafe_reason)) {
        switch_mode(kDescendMode, true, out.failsafe_reason);
        descending_for_position_ = true;  // position was refused: back to it once the estimate is
      }
    } else if (out.next_mode) {
      switch_mode(mode_id(out.next_mode), false, nullptr);
    } else if (out.publish_setpoint && !modes_[current_]->flags().external_setpoint &&
               setpoint_gate_.due(now, 20000)) {  // 50 Hz, as a position loop needs
      out.setpoint.timestamp = now;
      ctx_.topics.trajectory_setpoint.publish(out.setpoint);
    }
    if (out.publish_attitude_setpoint) {
      out.attitude_setpoint.timestamp = now;
      ctx_.topics.vehicle_attitude_setpoint.publish(out.attitude_setpoint);
    }
    // Auto-disarm: landed in land mode, or never took off.
    const float disarm_land = settings_.disarm_land;
    const float disarm_preflight = settings_.disarm_preflight;
    if (landed_ && took_off_ && disarm_land > 0 && (now - landed_since_) * 1e-6f > disarm_land) disarm(now);
    if (landed_ && !took_off_ && disarm_preflight > 0 && current_ != kTakeoffMode &&
        (now - armed_time_) * 1e-6f > disarm_preflight)
      disarm(now);
  }
  if (status_dirty_ || status_gate_.due(now, 100000)) publish_status(now);
}

}  // namespace nnfc::commander
