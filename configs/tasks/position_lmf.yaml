# Aerial Gym's PX4 position-setpoint task (CONVENTIONS.md), trained by `nnfc train`: the shipped lmf_ppo's
# variant of position.yaml (tilt scale 0.5, a sharp heading term, lighter velocity penalty 0.01, far scale 2 m),
# tilting into the estimated external force in ramped 2 N gusts. Seed 1 (`nnfc train --robot
# configs/robots/lmf.yaml --task configs/tasks/position_lmf.yaml --seed 1`) is lmf_ppo; seeds 2 and 3 miss
# the gust row's overshoot bar and the eval bar (0.150 m and 94%, 0.113 m and 93%; models/README.md).
task: position
policy_rate_hz: 100          # policy (and action hold) rate
sim_substeps: 2              # physics steps per policy step (RK4, dt = 1 / (rate * substeps))
episode_s: 5
crash_distance: 6.5          # m from the target
# The deployed heading slew and safety envelope in training, as position.yaml (deployed eval 69% -> 93%).
heading_slew_deg_s: 90
envelope_termination: true
# That envelope 20% tighter in training (limits x 0.8): the deployed eval's failures were trips of the real
# one on starts the policy reached in time (with the CAPS term: lmf 92% -> 96%, square RMSE +0.01 m). Unlike
# position.yaml all limits: with the rate limits alone lmf's eval drops to 93% (models/README.md). The tilt
# limit tighter still (x 0.75): a corner's own tilt adds to the tilt into a gust.
envelope_margin: {tilt: 0.75, rates: 0.8, speed: 0.8, position: 0.8, thrust: 0.8}
# The neural module's tilt into the estimated force (NN_EXTF_TILT, written into the policy's metadata, so
# lmf_ppo flies with it), growing with the gusts' ramp below: the suite's 2 N gust row 0.536 m RMSE / 0.70 m
# overshoot -> 0.368 / 0.094 (models/README.md).
extf_tilt: 1
extf_with_wind_ramp: true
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
  obs_latency_min_steps: 1
  obs_latency_max_steps: 6
  # Gusts (1 s correlation) ramped in over 24M-32M steps: the bar at 26.2M steps (ramped over 26M-34M,
  # seed 1 met it at 28.8M, 58-68 s: over the issue's 60 s in two of three runs; models/README.md).
  wind_force_std: 2.0
  wind_ramp_start_steps: 24000000
  wind_ramp_end_steps: 32000000
reward:
  pos_far_weight: 1.0
  pos_far_scale: 2.0
  pos_near_weight: 2.0
  pos_near_scale: 0.1
  pos_linear_weight: 0.3      # as position.yaml
  # Orientation split into tilt and heading (reward.ori_* stays available, off here): heading counts for
  # half of staying level, so a large yaw error never pays for flipping over.
  ori_weight: 0.0
  ori_scale: 0.2
  tilt_weight: 0.5
  tilt_scale: 0.5
  yaw_weight: 0.25             # 0.1 and 0.5 learned slower (30% / 50% at 92M steps, with the earlier penalties)
  # Sharp near the setpoint heading (1 - cos e over 0.02: half-weight at 11 deg) and a linear slope beyond:
  # with 0.2 alone the heading held settled 8.4 deg off, now 3.4 (models/README.md).
  yaw_scale: 0.02
  yaw_linear_weight: 0.1
  # Penalties w (1 - exp(-x)): x = |v|^2, |omega|^2, |a|^2, |a - a_prev|^2. Light ones: with 0.05 / 0.05 /
  # 0.2 the policy settled too slowly for 5 cm by 2 s (76% eval success after 200M steps).
  lin_vel_weight: 0.01
  ang_vel_weight: 0.01
  action_weight: 0.01
  action_rate_weight: 0.02     # with the CAPS term below; alone 0.03: hold std 0.0125, 0.05: 0.0109, 0.1: 0.0089 but eval 86%
  pos_arrive_weight: 3.0       # as position.yaml: +3 per step within 4 cm
  pos_arrive_radius: 0.04
  crash_penalty: 10.0
train:
  num_envs: 4096
  # 260 iterations, after the gusts' ramp; the eval is 98% / 97% / 96% / 95% at 26.2M / 28.8M / 31.5M /
  # 34.1M steps and drifts lower after (the gusts trade the far starts' precision). Without the gusts and
  # the tilt, 320 (the previous lmf_ppo).
  max_env_steps: 34078720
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
