# Aerial Gym's LMF (lmf1) quadrotor (CONVENTIONS.md). Body FRD, metres; motor order PX4 quad-X.
name: lmf
mass: 1.235
inertia: [[0.013, 0.0, 0.0], [0.0, 0.014, 0.0], [0.0, 0.0, 0.013]]
motor_model:
  max_thrust: 20.0
  max_rotor_speed: 1600.0
  time_constant_up: 0.025
  time_constant_down: 0.025
  thrust_curve_factor: 1.0
  torque_coefficient: 0.05
motors:
  - {position: [0.10, 0.10, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}     # 1 front-right, CCW
  - {position: [-0.10, -0.10, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}   # 2 rear-left, CCW
  - {position: [0.10, -0.10, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 3 front-left, CW
  - {position: [-0.10, 0.10, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 4 rear-right, CW
drag:
  linear: [0.10, 0.10, 0.20]
  quadratic: [0.02, 0.02, 0.04]
  angular: [0.002, 0.002, 0.002]
ground_contact: {crash_speed: 3.0, crash_tilt_deg: 60.0}
gyro: {rate_hz: 650.0, noise_std: 0.005, bias_std: 0.002, bias_walk_std: 0.0001}
accel: {rate_hz: 650.0, noise_std: 0.05, bias_std: 0.05, bias_walk_std: 0.001}
estimate: {rate_hz: 100.0, latency_ms: 10.0, position_noise_std: 0.001, velocity_noise_std: 0.005, attitude_noise_std: 0.002}
disturbance: {force_std: 0.0, torque_std: 0.0, correlation_time: 1.0}
