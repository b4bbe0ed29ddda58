// PPO in the form rl_games runs it for continuous control: Gaussian policy with a state-independent
// log-std (learned, or scheduled), separate value network, GAE(lambda), clipped surrogate, clipped value
// loss on normalized values, entropy and soft action-bound losses, KL-adaptive learning rate, running
// observation normalization (folded into the exported first layer).
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "learn/adam.h"
#include "learn/mlp.h"
#include "learn/rng.h"
#include "learn/running_stats.h"
#include "learn/thread_pool.h"
#include "learn/vec_env.h"

namespace nnfc::learn {

struct PpoConfig {
  std::vector<int> actor_hidden{64, 32};
  std::vector<int> critic_hidden{128, 64};
  Activation activation = Activation::Relu;  // hidden layers
  int horizon = 32;                          // steps per env per iteration
  int mini_epochs = 4;
  int minibatch_size = 8192;
  float gamma = 0.99f, lambda = 0.95f;
  float clip = 0.2f;
  bool clip_value = true;
  float critic_coef = 2.f;  // total loss: pg + 0.5 * critic_coef * value - entropy_coef * H + bounds
  float entropy_coef = 0.f;
  float bounds_coef = 1e-4f;  // rl_games' soft bound at |mu| = 1.1
  float lr = 3e-4f;
  bool kl_adaptive = true;
  float kl_threshold = 0.016f;
  float lr_min = 1e-6f, lr_max = 1e-2f;
  float max_grad_norm = 1.f;
  float init_log_std = 0.f;
  bool learn_log_std = true;
  float final_log_std = -1.5f;  // when not learned: linear schedule init -> final over schedule_iters
  int log_std_schedule_iters = 100;
  bool normalize_obs = true;
  bool normalize_value = true;
  bool normalize_advantage = true;
  bool value_bootstrap = true;  // on timeouts, add gamma * V(s) to the reward
  int threads = 0;              // 0: hardware concurrency
  std::uint64_t seed = 1;
  // CAPS's spatial smoothness (Mysore et al. 2021): spatial_weight * mean ||mu(s) - mu(s + e)||^2 joins the
  // loss, e ~ N(0, diag(spatial_std^2)) in raw observation units (one std per observation): the mean action
  // should not follow sensor noise. Off at weight 0.
  float spatial_weight = 0.f;
  std::vector<float> spatial_std;
};

struct IterationStats {
  long iteration = 0;
  long env_steps = 0;  // total so far
  int episodes = 0;    // finished in this iteration
  double mean_return = 0, mean_length = 0;
  double kl = 0, lr = 0, policy_loss = 0, value_loss = 0, entropy = 0, mean_std = 0;
  double spatial_loss = 0;  // mean ||mu(s) - mu(s + e)||^2 (PpoConfig::spatial_weight), before the weight
  std::vector<std::pair<std::string, double>> env_stats;
  // Wall time of this iteration, by phase (seconds).
  double t_sim = 0, t_rollout_forward = 0, t_train_forward = 0, t_train_backward = 0, t_other = 0;
};

// The PPO objective over one chunk of a minibatch (columns are samples), separated from the training loop
// so it can be checked on fixed numbers. For each sample: the clipped surrogate -min(r A, clip(r) A) with
// r = exp(logp - logp_old) under the Gaussian N(mu, exp(log_std)^2), the soft action bound at |mu| = 1.1,
// the (clipped) value loss on normalized values times 0.5 critic_coef, and KL(old || new). Gradients are
// of the minibatch mean (each term / M): dmu (A x m) and dv (1 x m) are written, dlog_std (A) accumulated.
struct PpoChunk {
  Eigen::Ref<const Mat> mu, v, actions, mu_old;  // A x m, 1 x m, A x m, A x m
  const float *logp_old, *adv, *ret, *v_old;     // m each (ret and v_old normalized)
};
struct PpoLossSums {
  double pg = 0, vl = 0, kl = 0, spatial = 0;  // sums over the chunk (not divided by M)
};
void ppo_chunk_loss(const PpoConfig& cfg, int M, const std::vector<float>& log_std,
                    const std::vector<float>& old_log_std, const PpoChunk& c, Mat& dmu, Mat& dv, double* dlog_std,
                    PpoLossSums& sums);

// CAPS's spatial term over one chunk: weight / M * sum over columns of ||mu - actor(Xp)||^2, where mu = actor(X)
// of the same columns and Xp their perturbed inputs. Adds d term / d mu to dmu (the caller backpropagates it
// through X's cache) and the perturbed branch's parameter gradient to grad; returns the sum of squares.
double spatial_smoothness_loss(const Mlp& actor, const Mat& mu, const MatRef& Xp, float weight, int M,
                               Mlp::Cache& cache, Mat& dmu, float* grad);

class Ppo {
 public:
  Ppo(VecEnv& env, const PpoConfig& cfg);
  ~Ppo();
  IterationStats iterate();  // one rollout + update

  // Deterministic policy (mean action, clipped) with the obs normalization folded into layer 0.
  DenseNet export_policy() const;
  const Mlp& actor() const { return actor_; }
  const Mlp& critic() const { return critic_; }
  const RunningStats& obs_stats() const { return obs_stats_; }
  const std::vector<float>& log_std() const { return log_std_; }
  long iteration() const { return iteration_; }
  float learning_rate() const { return lr_; }

  // Checkpoints (learn/checkpoint.h format).
  void save(const std::string& path) const;
  void load(const std::string& path);

 private:
  void normalize_obs(const float* raw, float* out, int n) const;
  void train(IterationStats& st);
  // iterate()'s phases (ppo.cpp): the rollout, the bootstrap value, the advantages; then train().
  struct Rollout {
    std::vector<float> sigma;         // exploration std per action
    float sum_log_std = 0;            // of the Gaussian's log-probability
    float vstd = 1, vmean = 0;        // critic output -> value
    double ret_sum = 0, len_sum = 0;  // over the episodes that ended in the rollout
    int episodes = 0;
  };
  Rollout begin_rollout();                                      // log_std's schedule, the noise, the value scale
  void rollout_step(int t, Rollout& r, IterationStats& st);     // actions, env step, episode ends
  void sample_actions(int t, const Rollout& r);                 // actor and critic at step t, sampled actions
  void bootstrap_values(const Rollout& r, IterationStats& st);  // next_value_: V of the state after the rollout
  void advantages();                                            // GAE(lambda): adv_, ret_
  void finish_stats(IterationStats& st, std::chrono::steady_clock::time_point t_iter) const;
  // train()'s pieces (ppo.cpp).
  struct Minibatch;
  void value_targets(std::vector<float>& ret_n, std::vector<float>& val_n);  // normalized
  void part_gradients(int part, int parts, const std::vector<int>& perm, int mb, const std::vector<float>& old_log_std,
                      Minibatch& b);  // one thread's share of a minibatch: forward, loss, backward
  // CAPS spatial term of one chunk (columns c0.. of the minibatch, means mu): adds to dmu and the actor gradient.
  void spatial_smoothness(int part, int parts, int c0, const Mat& mu, Mat& dmu, Minibatch& b);
  PpoLossSums reduce_parts(Minibatch& b, IterationStats& st) const;  // fixed order
  void apply_gradients(Minibatch& b, double kl);                     // clip, optimizer steps, KL-adaptive learning rate

  VecEnv& env_;
  PpoConfig cfg_;
  ThreadPool pool_;
  Mlp actor_, critic_;
  std::vector<float> log_std_;
  Adam actor_opt_, critic_opt_, log_std_opt_;
  RunningStats obs_stats_, value_stats_;
  float lr_;
  long iteration_ = 0, env_steps_ = 0;
  int N_, O_, A_, T_;

  // Rollout storage (column-major, sample index = t * N + env).
  std::vector<float> obs_raw_, obs_, act_, logp_, mu_, val_, rew_, adv_, ret_;
  std::vector<std::uint8_t> done_, timeout_;
  std::vector<float> cur_obs_raw_, next_value_;
  std::vector<double> ep_return_;
  std::vector<int> ep_length_;
  std::vector<Mlp::Cache> caches_;
};

}  // namespace nnfc::learn
