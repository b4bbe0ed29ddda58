// Aerial Gym's PX4 position-setpoint task on nnfc's simulator: 15 observations in ENU/FLU
// (CONVENTIONS.md), 4 actions in [-1, 1] mapped to per-motor newtons, a shaped reward, crash and time
// limits, random starts, domain randomization (mass, inertia, thrust coefficient, motor time constants,
// observation noise, actuation latency).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "learn/rng.h"
#include "learn/task_config.h"
#include "learn/thread_pool.h"
#include "learn/vec_env.h"
#include "modules/neural_control/envelope.h"
#include "modules/neural_control/observation.h"
#include "sim/batch.h"

namespace nnfc::learn {

inline constexpr int kObsSize = 15;
inline constexpr int kActSize = 4;
// The target's heading in the task and its deployed eval: ENU yaw 0 (east), the policies' own
// (CONVENTIONS.md), as a NED heading in rad.
inline constexpr float kTargetHeadingNed = 1.5707963268f;

// The policy's observation from the simulator's NED/FRD state (CONVENTIONS.md table).
// q = (w, x, y, z) rotates body FRD into world NED.
void make_observation(const float target_ned[3], const float pos_ned[3], const float vel_ned[3], const float q_wxyz[4],
                      const float rates_frd[3], float obs[kObsSize]);

struct RewardTerms {
  float position = 0, orientation = 0, lin_vel = 0, ang_vel = 0, action = 0, action_rate = 0, action_jump = 0;
  float total() const { return position + orientation - lin_vel - ang_vel - action - action_rate - action_jump; }
};
// From a noise-free observation and clipped actions; dt_scale = dt / 0.01 s.
RewardTerms reward_terms(const RewardConfig& r, const float obs[kObsSize], const float a[kActSize],
                         const float a_prev[kActSize], float dt_scale);

// Vehicle i's state in a batch: position and velocity (world NED), attitude (w, x, y, z; body FRD ->
// world NED), body rates (FRD), as make_observation takes them.
void batch_state(const sim::Batch& batch, int i, float p[3], float v[3], float q[4], float w[3]);

// The neural module's envelope parameters in `p` scaled by the task's training margins (< 1: tighter than
// the vehicle's; the thrust band about hover narrowed alike); a margin of 1 leaves its parameters as they are.
void tighten_envelope(core::Params& p, const TaskConfig::EnvelopeMargin& m);

// Random start (world NED relative to the target at the origin) per the task's init ranges.
sim::VehicleStateT<float> sample_start(const TaskConfig& task, Rng& rng, float hover_rotor_speed);

class PositionEnv : public VecEnv {
 public:
  PositionEnv(const sim::RobotConfig& robot, const TaskConfig& task, int num_envs, std::uint64_t seed, int threads);
  ~PositionEnv() override;
  int num_envs() const override { return n_; }
  int obs_size() const override { return kObsSize; }
  int action_size() const override { return kActSize; }
  void reset(std::uint64_t seed, float* obs) override;
  void step(const float* actions, float* obs, float* reward, std::uint8_t* done, std::uint8_t* timeout) override;
  std::vector<std::pair<std::string, double>> take_episode_stats() override;

  double sim_seconds() const { return sim_seconds_; }  // time spent inside the physics step

 private:
  void start_episode(int i);
  void observe(int i, float* obs, bool noisy);

  sim::RobotConfig robot_;
  TaskConfig task_;
  int n_;
  std::uint64_t seed_;
  std::unique_ptr<sim::Batch> batch_;
  ThreadPool pool_;
  float hover_speed_;
  std::vector<Rng> rng_;
  std::vector<float> prev_action_, cur_action_, noise_scale_, thrust_;
  std::vector<int> steps_, latency_;
  // Past positions and velocities (world NED) per env, newest first: the observation's estimate latency.
  int history_len_ = 1;
  std::vector<float> history_;
  std::vector<int> obs_latency_;
  void push_history(int i);
  // NED heading the policy holds per env (TaskConfig::heading_slew_deg_s > 0): the start's, then slewed
  // toward the target's each policy step; observations and rewards are in its frame.
  std::vector<float> hold_heading_;
  long long env_steps_ = 0;       // summed over the envs: the wind curriculum's clock
  float wind_ramp_ = 1.f;         // the curriculum's share of the gusts now (1 without a ramp)
  std::vector<float> force_est_;  // extf_k or extf_tilt: 3 per env, the external force estimate, N, world NED
  std::vector<neural_control::TiltRate> tilt_rate_;  // extf_tilt: the tilt's turn per env (observation.h)
  // The estimator's external force estimate (estimator/external_force_estimator.h) from the step just
  // simulated: the airframe mass x the specific force, minus the thrust asked for, low-passed. Its formula
  // without its resets: ExternalForceEstimator itself resets on a zero thrust, which exploration asks for
  // at times, and x500_ppo would no longer train byte for byte from its config (tried 2026-12-25).
  void update_force_estimate(int i, float dt);
  // The tilt's turn (observation.h's TiltRate) from the force estimate, once per policy step.
  void update_tilt_rate(int i, float dt);
  void tilt_force(int i, float h[3]) const;  // the h the tilt holds on env i's estimate (observation.h)
  void hold_frame(int i, float* o) const;
  // TaskConfig::envelope_termination: one envelope per env; judged_: the episode's first step is past
  // (a start the envelope refuses is the start's doing, not the policy's).
  std::vector<neural_control::Envelope> envelope_;
  std::vector<std::uint8_t> judged_, tripped_;
  void judge_envelope(int i, float dt);
  std::vector<std::uint64_t> episode_index_;
  int max_steps_;
  double sim_seconds_ = 0;
  // Stats of finished episodes.
  long finished_ = 0, crashed_ = 0;
  double final_dist_sum_ = 0;
  long near_count_ = 0;
  long envelope_trips_ = 0;
};

}  // namespace nnfc::learn
