# A 2 kg hexarotor in the motor order of PX4's Hexarotor X airframe (as we read PX4's airframe reference): 1 right (90 deg), 2 left (270), 3 front-left (330),
# 4 rear-right (150), 5 front-right (30), 6 rear-left (210); angles from the nose, clockwise seen from
# above; arm 0.275 m. Spin alternates around the frame. Body FRD, metres.
name: hexa
mass: 2.0
inertia: [[0.035, 0.0, 0.0], [0.0, 0.035, 0.0], [0.0, 0.0, 0.06]]
motor_model:
  max_thrust: 15.0
  max_rotor_speed: 1200.0
  time_constant_up: 0.02
  time_constant_down: 0.035
  thrust_curve_factor: 0.5
  torque_coefficient: 0.02
motors:
  - {position: [0.0, 0.275, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}         # 1 right, CW
  - {position: [0.0, -0.275, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}         # 2 left, CCW
  - {position: [0.238157, -0.1375, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}  # 3 front-left, CW
  - {position: [-0.238157, 0.1375, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}   # 4 rear-right, CCW
  - {position: [0.238157, 0.1375, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}    # 5 front-right, CCW
  - {position: [-0.238157, -0.1375, 0.0], axis: [0.0, 0.0, -1.0], direction: -1} # 6 rear-left, CW
drag:
  linear: [0.12, 0.12, 0.25]
  quadratic: [0.03, 0.03, 0.05]
  angular: [0.003, 0.003, 0.003]
ground_contact: {crash_speed: 3.0, crash_tilt_deg: 60.0}
gyro: {rate_hz: 500.0, noise_std: 0.005, bias_std: 0.002, bias_walk_std: 0.0001}
accel: {rate_hz: 500.0, noise_std: 0.05, bias_std: 0.05, bias_walk_std: 0.001}
estimate: {rate_hz: 100.0, latency_ms: 10.0, position_noise_std: 0.001, velocity_noise_std: 0.005, attitude_noise_std: 0.002}
disturbance: {force_std: 0.0, torque_std: 0.0, correlation_time: 1.0}
