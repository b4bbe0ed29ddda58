// The position-setpoint task's settings, read from configs/tasks/*.yaml (strict: unknown keys and bad
// values are errors naming the file and key).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

#include "learn/ppo.h"

namespace nnfc::learn {

class TaskConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RewardConfig {
  // Position: w_far * exp(-d / scale_far) + w_near * exp(-d / scale_near), d = |position error| (m).
  double pos_far_weight = 1.0, pos_far_scale = 1.0;
  double pos_near_weight = 2.0, pos_near_scale = 0.1;
  // Minus w * d: a slope that does not fade with distance, so approaching faster always pays.
  double pos_linear_weight = 0.0;
  // Plus w while within radius: the deployed eval's own success test (5 cm), so arriving earlier and
  // staying pay directly, not only through the smooth terms' slope.
  double pos_arrive_weight = 0.0, pos_arrive_radius = 0.05;
  // Orientation: w * exp(-(1 - cos(angle to level, yaw 0)) / scale).
  double ori_weight = 0.5, ori_scale = 0.2;
  // The same split in two, so yaw can count for less than staying upright (a large yaw error otherwise
  // pays for flipping over, which is faster than yawing on a multirotor): tilt angle of the body z axis
  // and the heading error of the body x axis, each w * exp(-(1 - cos(angle)) / scale).
  double tilt_weight = 0.0, tilt_scale = 0.2;
  double yaw_weight = 0.0, yaw_scale = 0.5;
  // Minus w x the heading error (rad): the exponential is flat near zero, where a few degrees cost nothing.
  double yaw_linear_weight = 0.0;
  // Penalties w (1 - exp(-x)) (per step at 100 Hz; every term is scaled by dt / 0.01 so returns are
  // rate-independent).
  double lin_vel_weight = 0.02;     // x = |v|^2
  double ang_vel_weight = 0.05;     // x = |omega|^2
  double action_weight = 0.05;      // x = |a|^2
  double action_rate_weight = 0.2;  // x = |a - a_prev|^2
  // Large one-step changes of a motor's action, beyond the limit: w sum_j max(0, |a_j - a_prev_j| - limit)^2.
  // Not saturating (at most 4 (2 - limit)^2 w), so a motor dropped to the floor and back costs in
  // proportion, where the saturating action-rate term costs a jump of 1 and of 2 alike. 0: off.
  double action_jump_weight = 0.0, action_jump_limit = 0.2;
  double crash_penalty = 10.0;
};

struct ObsNoise {  // standard deviations (Aerial Gym's training noise)
  double position = 0.001, euler = 3.14159265358979 / 1032, velocity = 0.002, rates = 0.001;
};

struct Randomization {  // uniform multiplicative ranges [1 - x, 1 + x]
  double mass = 0.1, inertia = 0.1, thrust_coefficient = 0.1, motor_time_constant = 0.3;
  double obs_noise_scale_min = 0.5, obs_noise_scale_max = 2.0;
  int latency_max_substeps = 1;  // actions take effect after 0..max physics substeps
  // Estimate latency as SITL has it (EstimateConfig::latency_ms): the position and velocity the policy
  // sees are this many policy steps old, drawn per episode in [min, max].
  int obs_latency_min_steps = 0, obs_latency_max_steps = 0;
  // Random external force in training (wind gusts: Gauss-Markov per world axis with the robot config's
  // correlation time), N std; < 0: the robot config's disturbance. A policy that has felt pushes holds
  // against them and against a vehicle heavier or weaker than its config (an unmodelled force too).
  double wind_force_std = -1;
  // A curriculum for them: no gusts before wind_ramp_start_steps env steps (summed over the envs),
  // wind_force_std from wind_ramp_end_steps on, linear in between; both 0: gusts from the start. Gusts
  // from the start slow learning (x500: the bar at 39.3M steps instead of 21.0M).
  double wind_ramp_start_steps = 0, wind_ramp_end_steps = 0;
};

struct InitRanges {
  double position = 1.0, roll_pitch_deg = 30, yaw_deg = 180, velocity = 0.5, rates = 0.2;
};

struct TaskConfig {
  std::string source;
  double policy_rate_hz = 100;
  int sim_substeps = 2;  // physics steps per policy step
  double episode_s = 5;
  double thrust_min = 0, thrust_max = 8;  // action -1..1 -> newtons
  double crash_distance = 6.5;            // m from the target ends the episode as a failure
  double crash_tilt_deg = 180;            // tilting further ends it as a failure too (180: never)
  // The heading the policy is asked to hold turns from the start's toward the target's at this rate, the
  // observation in its frame, as the neural module does with NN_YAW_SLEW (its default 90); 0: the
  // target's heading at once (the whole heading error in the first observation).
  double heading_slew_deg_s = 0;
  // The neural module's lean into the estimated external force (NN_EXTF_K, neural_control README) in
  // training and in the deployed eval: the target the policy sees moves by -F / (mass extf_k) horizontally,
  // F estimated as the estimator does (mass x specific force - thrust, low-passed extf_tau_s, as EXF_TAU).
  // Written into the policy's metadata, where the module takes it from. 0: off.
  double extf_k = 0, extf_tau_s = 0.03;
  // The module's tilt into that estimate (NN_EXTF_TILT): the attitude the policy sees relative to the tilt
  // that holds extf_tilt x F (observation.h's tilt_attitude_holding), in training and the deployed eval; written into
  // the policy's metadata. 0: off.
  double extf_tilt = 0;
  bool extf_with_wind_ramp = false;  // the lean and the tilt grow with the gusts' ramp (none before it starts)
  // The neural module's safety envelope (its own code, the NN_* defaults, the nominal airframe) judges
  // every policy step on the true state from the episode's second step on; a fault ends the episode as a
  // crash. The deployed eval counts such a start as failed; on the vehicle it is a failover.
  bool envelope_termination = false;
  // That envelope tighter than the vehicle's by these factors (limits x margin; the thrust band about hover
  // narrowed alike), so a policy that keeps it in training keeps the real one on a noisy estimate. 1: as
  // deployed. YAML `envelope_margin`: one number for all, or a mapping of the groups below.
  struct EnvelopeMargin {
    double tilt = 1.0;      // NN_MAX_TILT (the predicted tilt)
    double rates = 1.0;     // NN_MAX_RATE, NN_MAX_YAW_RATE
    double speed = 1.0;     // NN_MAX_SPEED
    double position = 1.0;  // NN_MAX_POS_ERR (the predicted stop)
    double thrust = 1.0;    // NN_THR_MIN..NN_THR_MAX about hover
    bool operator==(const EnvelopeMargin&) const = default;
  } envelope_margin;
  InitRanges init;
  ObsNoise noise;
  Randomization randomization;
  RewardConfig reward;
  // Training run
  int num_envs = 4096;
  long max_env_steps = 100'000'000;
  double max_minutes = 10;
  int checkpoint_every = 50;  // iterations
  PpoConfig ppo;
  // Evaluation (nnfc eval and the training run's periodic checks)
  int eval_starts = 100;
  double eval_distance = 1.0;  // ideal eval: starts exactly this far away
  // Deployed eval (the default): starts cover the missions' steps. Position error uniform per axis up
  // to eval_position, speed up to eval_speed in a random direction, tilt and heading as init.
  double eval_position = 2.0, eval_speed = 1.0;
  double eval_hold_std_max = 0.01;  // quality bar: mean motor-command std over the last 2 s
  double eval_reach_s = 2.0;
  double eval_tolerance = 0.05;
  std::uint64_t eval_seed = 1000;
};

// The observation noise model's standard deviation per observation, in the 15-value layout (CONVENTIONS.md:
// position error, rotation matrix entries, velocity, rates): the CAPS term's perturbation (ppo.spatial_*).
std::vector<float> observation_noise_std(const ObsNoise& noise);

TaskConfig load_task_config(const std::string& path);
TaskConfig parse_task_config(const std::string& yaml_text, const std::string& source);

}  // namespace nnfc::learn
