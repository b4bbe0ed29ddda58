# Holybro X500 as in Aerial Gym (CONVENTIONS.md). Body FRD, metres; motor order PX4 quad-X.
# direction +1: reaction torque about +z FRD (propeller turns counter-clockwise seen from above).
name: x500
mass: 1.656                      # 1.4 body + 4 x 0.064
inertia: [[0.0139, 0.0, 0.0], [0.0, 0.0139, 0.0], [0.0, 0.0, 0.0246]]
motor_model:                     # shared by all motors (a motor entry may override any of these)
  max_thrust: 20.0               # N per motor (the policy's action range is 0-8 N)
  max_rotor_speed: 1530.0        # rad/s at command 1 (k = 8.54e-6 N/(rad/s)^2, as PX4's gz x500)
  time_constant_up: 0.0125
  time_constant_down: 0.025
  thrust_curve_factor: 1.0       # THR_MDL_FAC: rotor speed proportional to the command
  torque_coefficient: 0.025      # m: yaw torque per newton of thrust
motors:
  - {position: [0.174, 0.174, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}     # 1 front-right, CCW
  - {position: [-0.174, -0.174, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}   # 2 rear-left, CCW
  - {position: [0.174, -0.174, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 3 front-left, CW
  - {position: [-0.174, 0.174, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 4 rear-right, CW
drag:
  linear: [0.10, 0.10, 0.20]     # N/(m/s), body axes
  quadratic: [0.02, 0.02, 0.04]  # N/(m/s)^2
  angular: [0.002, 0.002, 0.002] # N m/(rad/s)
ground_contact: {crash_speed: 3.0, crash_tilt_deg: 60.0}
gyro: {rate_hz: 650.0, noise_std: 0.005, bias_std: 0.002, bias_walk_std: 0.0001}
accel: {rate_hz: 650.0, noise_std: 0.05, bias_std: 0.05, bias_walk_std: 0.001}
estimate: {rate_hz: 100.0, latency_ms: 10.0, position_noise_std: 0.001, velocity_noise_std: 0.005, attitude_noise_std: 0.002}
disturbance: {force_std: 0.0, torque_std: 0.0, correlation_time: 1.0}
