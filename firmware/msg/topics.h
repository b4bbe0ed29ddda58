// The board's set of topics: one Topic<T> per message, all in one struct that the board owns (static
// storage on the microcontroller; one per simulated vehicle on the host). Modules get a reference to it.
// Adding a topic: write its header here, add one X(...) line to NNFC_TOPICS.
#pragma once
#include <string.h>

#include "core/topic.h"
#include "msg/actuator_motors.h"
#include "msg/battery_status.h"
#include "msg/external_force_estimate.h"
#include "msg/home_position.h"
#include "msg/hover_thrust_estimate.h"
#include "msg/mission_status.h"
#include "msg/mode_status.h"
#include "msg/neural_control.h"
#include "msg/sensor_accel.h"
#include "msg/sensor_gyro.h"
#include "msg/trajectory_setpoint.h"
#include "msg/vehicle_angular_velocity.h"
#include "msg/vehicle_attitude.h"
#include "msg/vehicle_attitude_setpoint.h"
#include "msg/vehicle_command.h"
#include "msg/vehicle_command_ack.h"
#include "msg/vehicle_control_mode.h"
#include "msg/vehicle_local_position.h"
#include "msg/vehicle_odometry.h"
#include "msg/vehicle_rates_setpoint.h"
#include "msg/vehicle_status.h"
#include "msg/vehicle_thrust_setpoint.h"
#include "msg/vehicle_torque_setpoint.h"

// X(member name, message struct)
#define NNFC_TOPICS(X)                                      \
  X(sensor_gyro, sensor_gyro_s)                             \
  X(sensor_accel, sensor_accel_s)                           \
  X(vehicle_odometry, vehicle_odometry_s)                   \
  X(vehicle_angular_velocity, vehicle_angular_velocity_s)   \
  X(vehicle_attitude, vehicle_attitude_s)                   \
  X(vehicle_local_position, vehicle_local_position_s)       \
  X(trajectory_setpoint, trajectory_setpoint_s)             \
  X(vehicle_attitude_setpoint, vehicle_attitude_setpoint_s) \
  X(vehicle_rates_setpoint, vehicle_rates_setpoint_s)       \
  X(vehicle_torque_setpoint, vehicle_torque_setpoint_s)     \
  X(vehicle_thrust_setpoint, vehicle_thrust_setpoint_s)     \
  X(actuator_motors, actuator_motors_s)                     \
  X(vehicle_control_mode, vehicle_control_mode_s)           \
  X(vehicle_status, vehicle_status_s)                       \
  X(vehicle_command, vehicle_command_s)                     \
  X(vehicle_command_ack, vehicle_command_ack_s)             \
  X(neural_control, neural_control_s)                       \
  X(mission_status, mission_status_s)                       \
  X(home_position, home_position_s)                         \
  X(mode_status, mode_status_s)                             \
  X(battery_status, battery_status_s)                       \
  X(hover_thrust_estimate, hover_thrust_estimate_s)         \
  X(external_force_estimate, external_force_estimate_s)

namespace nnfc::msg {

struct Topics {
#define NNFC_X(member, type) core::Topic<type> member;
  NNFC_TOPICS(NNFC_X)
#undef NNFC_X

  // Calls f(core::TopicBase&) for each topic, in NNFC_TOPICS order.
  template <class F>
  void for_each(F&& f) {
#define NNFC_X(member, type) f(static_cast<core::TopicBase&>(member));
    NNFC_TOPICS(NNFC_X)
#undef NNFC_X
  }
  core::TopicBase* find(const char* name) {
    core::TopicBase* found = nullptr;
    for_each([&](core::TopicBase& t) {
      if (!found && strcmp(t.name(), name) == 0) found = &t;
    });
    return found;
  }
};

}  // namespace nnfc::msg
