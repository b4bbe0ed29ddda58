# A Crazyflie 2.x-class 27 g quadrotor (published identification values: inertia ~1.66e-5/1.67e-5/2.93e-5
# kg m^2, 46 mm arm to the diagonal, k_F = 3.16e-10 N/rpm^2, k_M/k_F = 0.0251 m, ~21700 rpm max).
# Body FRD, metres; motor order PX4 quad-X.
name: crazyflie
mass: 0.027
inertia: [[1.657e-5, 0.0, 0.0], [0.0, 1.666e-5, 0.0], [0.0, 0.0, 2.926e-5]]
motor_model:
  max_thrust: 0.149              # N per motor (thrust-to-weight ~2.25)
  max_rotor_speed: 2272.0        # rad/s (21700 rpm)
  time_constant_up: 0.015
  time_constant_down: 0.03
  thrust_curve_factor: 1.0
  torque_coefficient: 0.0251
motors:
  - {position: [0.0325, 0.0325, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}     # 1 front-right, CCW
  - {position: [-0.0325, -0.0325, 0.0], axis: [0.0, 0.0, -1.0], direction: 1}   # 2 rear-left, CCW
  - {position: [0.0325, -0.0325, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 3 front-left, CW
  - {position: [-0.0325, 0.0325, 0.0], axis: [0.0, 0.0, -1.0], direction: -1}   # 4 rear-right, CW
drag:
  linear: [0.0025, 0.0025, 0.005]
  quadratic: [0.0, 0.0, 0.0]
  angular: [1.0e-6, 1.0e-6, 1.0e-6]
ground_contact: {crash_speed: 2.0, crash_tilt_deg: 60.0}
gyro: {rate_hz: 500.0, noise_std: 0.005, bias_std: 0.002, bias_walk_std: 0.0001}
accel: {rate_hz: 500.0, noise_std: 0.05, bias_std: 0.05, bias_walk_std: 0.001}
estimate: {rate_hz: 100.0, latency_ms: 10.0, position_noise_std: 0.001, velocity_noise_std: 0.005, attitude_noise_std: 0.002}
disturbance: {force_std: 0.0, torque_std: 0.0, correlation_time: 1.0}
