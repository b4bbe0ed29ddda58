# Aerial Gym's PX4 position-setpoint task (CONVENTIONS.md), trained by `nnfc train`.
task: position
policy_rate_hz: 100          # policy (and action hold) rate
sim_substeps: 2              # physics steps per policy step (RK4, dt = 1 / (rate * substeps))
episode_s: 5
crash_distance: 6.5          # m from the target
# As the neural module flies (NN_YAW_SLEW, its safety envelope): the heading asked for turns from the
# start's toward the target's at 90 deg/s, and an envelope fault ends the episode as a crash. Deployed
# eval 56% -> 76% (slew) -> 86% (and the envelope), square overshoot 0.12 -> 0.03 m.
heading_slew_deg_s: 90
envelope_termination: true
# Its rate limits 20% tighter in training (x 0.8): without, 4 of the deployed eval's starts trip NN_MAX_RATE
# (eval 94%). The other limits as deployed: all x 0.8 cost square RMSE (seed 2: 0.365-0.367 m nominal and
# 0.372 with mass x1.2 -> 0.360-0.362 and 0.368-0.369; tilt x 0.8 alone 0.369-0.371).
envelope_margin: {rates: 0.8}
# The neural module's lean into the estimated external force (NN_EXTF_K), trained with and written into
# the policy: with the gusts below, the suite's 2 N gust row went from 0.433 m RMSE / 0.41 m overshoot
# (the previous x500_ppo, leaning or not: 0.378 / 0.17 with k 10) to 0.357 / 0.10.
extf_k: 10
action: {thrust_min: 0.0, thrust_max: 8.0}   # a in [-1,1] -> T = (a+1)/2 (max-min) + min, newtons
init:                        # uniform ranges of the random starts (target at the origin)
  position: 2.0              # m per axis: covers the missions' steps (the square's 1.4 m) and the deployed eval
  roll_pitch_deg: 30
  yaw_deg: 180
  velocity: 1.0              # m/s per axis
  rates: 0.2                 # rad/s per axis
observation_noise:           # std devs (Aerial Gym's)
  position: 0.001
  euler: 0.0030442           # pi / 1032
  velocity: 0.005            # SITL's estimate (Aerial Gym: 0.002)
  rates: 0.003               # SITL's gyro after its 40 Hz low-pass (Aerial Gym: 0.001)
randomization:               # uniform multiplicative ranges [1-x, 1+x] per episode
  mass: 0.2                  # x0.8..x1.2 (payload)
  inertia: 0.1
  thrust_coefficient: 0.1
  motor_time_constant: 0.8   # the paper's sim-to-real gap: x0.2..x1.8 (with 0.3 a x2 vehicle failed over in SITL)
  obs_noise_scale_min: 0.5
  obs_noise_scale_max: 2.0
  latency_max_substeps: 1    # 0..1 physics substeps (0-5 ms) before a new action acts
  # Estimate latency as deployed: position and velocity 1-N policy steps old (SITL: 10 ms, the robustness
  # suite 30 ms). Without it the policy limit-cycles on SITL's 10 ms (hold std 0.13 -> 0.008 with it).
  # Up to 60 ms: SITL's 30 ms plus its 100 Hz estimate held for up to 10 ms sits at the edge of 1-4 steps
  # (hold std 0.079 at 30 ms with 1-4, 0.008 with 1-6).
  obs_latency_min_steps: 1
  obs_latency_max_steps: 6
  # Gusts (1 s correlation) from 16M env steps, full from 26M: from the start they slowed the bar to 39.3M
  # steps (89 s); after it the policy learns to hold against them with the lean.
  wind_force_std: 2.5
  wind_ramp_start_steps: 16000000
  wind_ramp_end_steps: 26000000
reward:
  pos_far_weight: 1.0
  pos_far_scale: 1.0
  pos_near_weight: 2.0
  pos_near_scale: 0.1
  # Minus 0.3 x distance: far starts keep a slope the exponentials lose (eval 86% -> 92%).
  pos_linear_weight: 0.3
  # Orientation split into tilt and heading (reward.ori_* stays available, off here): heading counts for
  # half of staying level, so a large yaw error never pays for flipping over.
  ori_weight: 0.0
  ori_scale: 0.2
  tilt_weight: 0.5
  tilt_scale: 1.0              # 0.2 made tilting for speed cost more than arriving paid (eval 77% -> 80%, faster learning)
  yaw_weight: 0.25             # 0.1 and 0.5 learned slower (30% / 50% at 92M steps, with the earlier penalties)
  yaw_scale: 0.5
  # Penalties w (1 - exp(-x)): x = |v|^2, |omega|^2, |a|^2, |a - a_prev|^2. Light ones: with 0.05 / 0.05 /
  # 0.2 the policy settled too slowly for 5 cm by 2 s (76% eval success after 200M steps).
  lin_vel_weight: 0.02
  ang_vel_weight: 0.01
  action_weight: 0.01
  action_rate_weight: 0.02     # with the CAPS term below; alone 0.015: hold std 0.0092-0.0100 in SITL, 0.03: 0.0075-0.0082
  # Plus 3 per step within 4 cm: the eval's own success test (5 cm by 2 s and after), 1 cm inside it.
  # Eval 57% -> 77% (weight 1) -> 84% (weight 3).
  pos_arrive_weight: 3.0
  pos_arrive_radius: 0.04
  crash_penalty: 10.0
train:
  num_envs: 4096
  # 240 iterations (the shipped x500_ppo), about 70 s on a 2-core machine: the eval's bar is first met at
  # 26.2M steps, 57-58 s (21.0M before the deployed eval's envelope judged as the module's); with the
  # gusts the eval drifts between 89% and 96% after it (96% here, 89% at 320 iterations, where the gust
  # row was 0.081 m instead of 0.100).
  max_env_steps: 31457280
  max_minutes: 30
  checkpoint_every: 50
ppo:
  actor_hidden: [64, 32]     # deployed shape 15-64-32-4
  critic_hidden: [64, 64]
  activation: relu
  horizon: 32
  mini_epochs: 3
  minibatch_size: 16384        # 8 minibatches x 3 epochs per 131k-step rollout
  gamma: 0.99
  lambda: 0.99                 # long credit assignment; 0.95 and 0.98 reached less (models/README.md)
  clip: 0.2
  clip_value: true
  critic_coef: 2.0
  entropy_coef: 0.0
  bounds_coef: 0.0001
  lr: 0.0003
  kl_adaptive: true
  kl_threshold: 0.016
  lr_min: 0.00001
  lr_max: 0.001
  max_grad_norm: 1.0
  init_log_std: -0.5
  learn_log_std: true
  seed: 1
  # CAPS's spatial smoothness (Mysore et al. 2021): the mean action may not change when the observation moves
  # by 5x the sensor noise model (observation_noise). SITL hold std x500 0.0078 -> 0.0034, lmf 0.0113 ->
  # 0.0034, without the RMSE the action-rate term cost; 21-28% more wall time per env step, 20% fewer
  # steps to the quality bar (x500: 50.2 s to it, 49.5 s before).
  spatial_smoothness_weight: 1
  spatial_smoothness_noise: {position: 5, euler: 5, velocity: 5, rates: 5}
eval:
  starts: 100
  distance: 1.0
  reach_s: 2.0
  tolerance: 0.05
  seed: 1000
