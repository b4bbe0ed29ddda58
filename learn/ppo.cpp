#include "learn/ppo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "learn/checkpoint.h"

namespace nnfc::learn {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr float kLog2Pi = 1.8378770664093453f;

// fn(p, b, e) on the pool for each part p's share [b, e) of n items (a fixed split: the same on every run).
template <class Fn>
void for_parts(ThreadPool& pool, int n, Fn&& fn) {
  const int parts = pool.size();
  pool.run(parts, [&](int p) {
    int b, e;
    split_range(n, parts, p, b, e);
    if (b < e) fn(p, b, e);
  });
}

std::vector<int> layer_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}
}  // namespace

Ppo::Ppo(VecEnv& env, const PpoConfig& cfg)
    : env_(env),
      cfg_(cfg),
      pool_(cfg.threads > 0 ? cfg.threads : ThreadPool::default_threads()),
      actor_(layer_sizes(env.obs_size(), cfg.actor_hidden, env.action_size()), cfg.activation, Activation::None),
      critic_(layer_sizes(env.obs_size(), cfg.critic_hidden, 1), cfg.activation, Activation::None),
      log_std_(env.action_size(), cfg.init_log_std),
      actor_opt_(actor_.num_params()),
      critic_opt_(critic_.num_params()),
      log_std_opt_(env.action_size()),
      obs_stats_(env.obs_size()),
      value_stats_(1),
      lr_(cfg.lr),
      N_(env.num_envs()),
      O_(env.obs_size()),
      A_(env.action_size()),
      T_(cfg.horizon) {
  if (T_ <= 0 || cfg.mini_epochs <= 0 || cfg.minibatch_size <= 0)
    throw std::invalid_argument("ppo: horizon, mini_epochs and minibatch_size must be positive");
  if (cfg.spatial_weight > 0 && static_cast<int>(cfg.spatial_std.size()) != O_)
    throw std::invalid_argument("ppo: spatial_std needs one standard deviation per observation");
  std::mt19937_64 init_rng(cfg.seed);
  actor_.init(init_rng, 0.01f);  // near-zero initial actions: start from the middle of the action range
  critic_.init(init_rng, 1.f);
  const std::size_t B = static_cast<std::size_t>(N_) * T_;
  obs_raw_.resize(B * O_);
  obs_.resize(B * O_);
  act_.resize(B * A_);
  mu_.resize(B * A_);
  logp_.resize(B);
  val_.resize(B);
  rew_.resize(B);
  adv_.resize(B);
  ret_.resize(B);
  done_.resize(B);
  timeout_.resize(B);
  cur_obs_raw_.resize(static_cast<std::size_t>(N_) * O_);
  next_value_.resize(N_);
  ep_return_.assign(N_, 0.0);
  ep_length_.assign(N_, 0);
  caches_.resize(pool_.size() * 3);  // per part: actor, critic, perturbed actor
  env_.reset(cfg.seed, cur_obs_raw_.data());
}

Ppo::~Ppo() = default;

void Ppo::normalize_obs(const float* raw, float* out, int n) const {
  if (!cfg_.normalize_obs) {
    std::copy(raw, raw + static_cast<std::size_t>(n) * O_, out);
    return;
  }
  std::vector<float> m(O_), is(O_);
  for (int k = 0; k < O_; ++k) {
    m[k] = obs_stats_.mean(k);
    is[k] = obs_stats_.inv_std(k);
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < O_; ++k)
      out[static_cast<std::size_t>(i) * O_ + k] = (raw[static_cast<std::size_t>(i) * O_ + k] - m[k]) * is[k];
}

// One iteration: the rollout (T_ steps of every env with sampled actions), the value of the state after
// it, the advantages, the update (train()), then the observation statistics and the iteration's figures.
IterationStats Ppo::iterate() {
  IterationStats st;
  const auto t_iter = Clock::now();
  Rollout r = begin_rollout();
  for (int t = 0; t < T_; ++t) rollout_step(t, r, st);
  bootstrap_values(r, st);
  advantages();
  env_steps_ += static_cast<long>(N_) * T_;
  st.episodes = r.episodes;
  st.mean_return = r.episodes ? r.ret_sum / r.episodes : 0;
  st.mean_length = r.episodes ? r.len_sum / r.episodes : 0;
  st.env_stats = env_.take_episode_stats();

  train(st);
  if (cfg_.normalize_obs) obs_stats_.update(obs_raw_.data(), static_cast<long>(N_) * T_);
  ++iteration_;
  finish_stats(st, t_iter);
  return st;
}

// The exploration noise of this iteration (log_std on its schedule unless learned) and the critic's scale.
Ppo::Rollout Ppo::begin_rollout() {
  if (!cfg_.learn_log_std) {
    const float f = std::min(1.f, static_cast<float>(iteration_) / std::max(1, cfg_.log_std_schedule_iters));
    for (float& v : log_std_) v = cfg_.init_log_std + f * (cfg_.final_log_std - cfg_.init_log_std);
  }
  Rollout r;
  r.sigma.resize(A_);
  for (int j = 0; j < A_; ++j) {
    r.sigma[j] = std::exp(log_std_[j]);
    r.sum_log_std += log_std_[j];
  }
  r.vstd = cfg_.normalize_value ? value_stats_.stddev(0) : 1.f;
  r.vmean = cfg_.normalize_value ? value_stats_.mean(0) : 0.f;
  return r;
}

// Rollout step t: the actions, one step of every env, the episodes that ended, the timeout bootstrap.
void Ppo::rollout_step(int t, Rollout& r, IterationStats& st) {
  auto t0 = Clock::now();
  sample_actions(t, r);
  st.t_rollout_forward += seconds_since(t0);
  const std::size_t base = static_cast<std::size_t>(t) * N_;
  t0 = Clock::now();
  env_.step(act_.data() + base * A_, cur_obs_raw_.data(), rew_.data() + base, done_.data() + base,
            timeout_.data() + base);
  st.t_sim += seconds_since(t0);
  for (int i = 0; i < N_; ++i) {
    const std::size_t s = base + i;
    ep_return_[i] += rew_[s];
    ep_length_[i] += 1;
    if (done_[s]) {
      r.ret_sum += ep_return_[i];
      r.len_sum += ep_length_[i];
      ++r.episodes;
      ep_return_[i] = 0;
      ep_length_[i] = 0;
    }
    if (cfg_.value_bootstrap && timeout_[s]) rew_[s] += cfg_.gamma * val_[s];
  }
}

// Actor and critic on the current observations (stored raw and normalized at step t); the actions sampled
// around the actor's mean (a fixed split per part, each part its own random stream), their log-probability
// and the value.
void Ppo::sample_actions(int t, const Rollout& r) {
  const std::size_t base = static_cast<std::size_t>(t) * N_;
  float* obs = obs_.data() + base * O_;
  std::copy(cur_obs_raw_.begin(), cur_obs_raw_.end(), obs_raw_.begin() + base * O_);
  normalize_obs(cur_obs_raw_.data(), obs, N_);
  for_parts(pool_, N_, [&](int p, int b, int e) {
    Eigen::Map<const Mat> X(obs + static_cast<std::size_t>(b) * O_, O_, e - b);
    const Mat& v = critic_.forward(X, caches_[2 * p + 1]);
    const Mat& mu = actor_.forward(X, caches_[2 * p]);
    Rng rng(cfg_.seed, static_cast<std::uint64_t>(iteration_) * 1000003ull + t, static_cast<std::uint64_t>(p) + 1);
    for (int i = b; i < e; ++i) {
      const std::size_t s = base + i;
      float lp = 0;
      for (int j = 0; j < A_; ++j) {
        const float z = static_cast<float>(rng.normal());
        const float m = mu(j, i - b);
        mu_[s * A_ + j] = m;
        act_[s * A_ + j] = m + r.sigma[j] * z;
        lp += -0.5f * z * z;
      }
      logp_[s] = lp - r.sum_log_std - 0.5f * A_ * kLog2Pi;
      val_[s] = v(0, i - b) * r.vstd + r.vmean;
    }
  });
}

// The value of the state after the last step (next_value_), where GAE starts.
void Ppo::bootstrap_values(const Rollout& r, IterationStats& st) {
  auto t0 = Clock::now();
  std::vector<float> tmp(static_cast<std::size_t>(N_) * O_);
  normalize_obs(cur_obs_raw_.data(), tmp.data(), N_);
  for_parts(pool_, N_, [&](int p, int b, int e) {
    Eigen::Map<const Mat> X(tmp.data() + static_cast<std::size_t>(b) * O_, O_, e - b);
    const Mat& v = critic_.forward(X, caches_[2 * p + 1]);
    for (int i = b; i < e; ++i) next_value_[i] = v(0, i - b) * r.vstd + r.vmean;
  });
  st.t_rollout_forward += seconds_since(t0);
}

// GAE(lambda), backwards in time: adv_ and the value targets ret_.
void Ppo::advantages() {
  for (int i = 0; i < N_; ++i) {
    float last = 0, next_v = next_value_[i];
    for (int t = T_ - 1; t >= 0; --t) {
      const std::size_t s = static_cast<std::size_t>(t) * N_ + i;
      const float nonterminal = done_[s] ? 0.f : 1.f;
      const float delta = rew_[s] + cfg_.gamma * next_v * nonterminal - val_[s];
      last = delta + cfg_.gamma * cfg_.lambda * nonterminal * last;
      adv_[s] = last;
      ret_[s] = last + val_[s];
      next_v = val_[s];
    }
  }
}

// The iteration's counters, learning rate, mean exploration std, and the time not in the other phases.
void Ppo::finish_stats(IterationStats& st, Clock::time_point t_iter) const {
  st.iteration = iteration_;
  st.env_steps = env_steps_;
  st.lr = lr_;
  double ms = 0;
  for (float v : log_std_) ms += std::exp(v);
  st.mean_std = ms / A_;
  st.t_other = seconds_since(t_iter) - st.t_sim - st.t_rollout_forward - st.t_train_forward - st.t_train_backward;
}

void ppo_chunk_loss(const PpoConfig& cfg, int M, const std::vector<float>& log_std,
                    const std::vector<float>& old_log_std, const PpoChunk& c, Mat& dmu, Mat& dv, double* dlog_std,
                    PpoLossSums& sums) {
  const int A = static_cast<int>(log_std.size());
  const int m = static_cast<int>(c.mu.cols());
  std::vector<float> inv_var(A), kl_const(A), inv_2var(A);
  float sum_ls = 0;
  for (int j = 0; j < A; ++j) {
    const float sigma = std::exp(log_std[j]), old_sigma = std::exp(old_log_std[j]);
    inv_var[j] = 1.f / (sigma * sigma);
    sum_ls += log_std[j];
    // KL(old || new) per dimension = log(sn/so) + (so^2 + dm^2) / (2 sn^2) - 1/2: all but dm^2 fixed here.
    inv_2var[j] = 0.5f * inv_var[j];
    kl_const[j] = std::log(sigma / old_sigma) + old_sigma * old_sigma * inv_2var[j] - 0.5f;
  }
  const float invM = 1.f / static_cast<float>(M);
  dmu.resize(A, m);
  dv.resize(1, m);
  for (int s = 0; s < m; ++s) {
    float lp = -sum_ls - 0.5f * A * kLog2Pi;
    for (int j = 0; j < A; ++j) {
      const float d = c.actions(j, s) - c.mu(j, s);
      lp -= 0.5f * d * d * inv_var[j];
    }
    const float ratio = std::exp(lp - c.logp_old[s]);
    const float adv = c.adv[s];
    const float rc = std::clamp(ratio, 1.f - cfg.clip, 1.f + cfg.clip);
    const float s1 = -adv * ratio, s2 = -adv * rc;
    sums.pg += std::max(s1, s2);
    // d loss / d logp (mean over the minibatch); zero where the clipped term is the active one.
    const float dlp = (s1 >= s2) ? -adv * ratio * invM : 0.f;
    for (int j = 0; j < A; ++j) {
      const float d = c.actions(j, s) - c.mu(j, s);
      float gm = dlp * d * inv_var[j];  // d loss/d mu = dlp * dlogp/dmu, dlogp/dmu = d/var
      const float mj = c.mu(j, s);
      if (mj > 1.1f) gm += cfg.bounds_coef * 2.f * (mj - 1.1f) * invM;
      if (mj < -1.1f) gm += cfg.bounds_coef * 2.f * (mj + 1.1f) * invM;
      dmu(j, s) = gm;
      dlog_std[j] += dlp * (d * d * inv_var[j] - 1.f);
      const float dm = c.mu_old(j, s) - c.mu(j, s);
      sums.kl += kl_const[j] + dm * dm * inv_2var[j];
    }
    // Clipped value loss on normalized values.
    const float vv = c.v(0, s), R = c.ret[s], vo = c.v_old[s];
    const float vcl = vo + std::clamp(vv - vo, -cfg.clip, cfg.clip);
    const float l1 = (vv - R) * (vv - R), l2 = (vcl - R) * (vcl - R);
    const float k = 0.5f * cfg.critic_coef * invM;
    if (!cfg.clip_value || l1 >= l2) {
      dv(0, s) = k * 2.f * (vv - R);
      sums.vl += l1;
    } else {
      const bool inside = std::abs(vv - vo) < cfg.clip;
      dv(0, s) = inside ? k * 2.f * (vcl - R) : 0.f;
      sums.vl += l2;
    }
  }
}

namespace {

// Advantages to zero mean and unit standard deviation over the batch (double accumulation).
void normalize_advantages(std::vector<float>& adv) {
  const int B = static_cast<int>(adv.size());
  double m = 0, v = 0;
  for (float a : adv) m += a;
  m /= B;
  for (float a : adv) v += (a - m) * (a - m);
  const float inv = static_cast<float>(1.0 / (std::sqrt(v / B) + 1e-8));
  for (float& a : adv) a = static_cast<float>((a - m) * inv);
}

// The sample order of one epoch: a Fisher-Yates shuffle seeded by (seed, iteration, epoch).
void shuffle_samples(std::vector<int>& perm, std::uint64_t seed, long iteration, int epoch) {
  const int B = static_cast<int>(perm.size());
  for (int i = 0; i < B; ++i) perm[i] = i;
  Rng rng(seed, 0x5EEDull + static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(epoch));
  for (int i = B - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(static_cast<std::uint64_t>(i) + 1)]);
}

// Scales all gradients by one factor so that their joint norm is at most max_norm (log_std's gradient
// counts only when log_std is learned).
void clip_gradient_norm(double max_norm, bool with_log_std, std::vector<float>& g_actor, std::vector<float>& g_critic,
                        std::vector<float>& g_ls) {
  double n2 = 0;
  for (float g : g_actor) n2 += static_cast<double>(g) * g;
  for (float g : g_critic) n2 += static_cast<double>(g) * g;
  if (with_log_std)
    for (float g : g_ls) n2 += static_cast<double>(g) * g;
  const double norm = std::sqrt(n2);
  if (norm > max_norm) {
    const float k = static_cast<float>(max_norm / (norm + 1e-6));
    for (float& g : g_actor) g *= k;
    for (float& g : g_critic) g *= k;
    for (float& g : g_ls) g *= k;
  }
}

}  // namespace

// train()'s scratch: the targets, one minibatch's gathered columns, each thread part's gradients and
// sums, and their fixed-order reduction.
struct Ppo::Minibatch {
  struct PartSums {
    double pg = 0, vl = 0, kl = 0, spatial = 0;
    double t_fwd = 0, t_bwd = 0;
  };
  Minibatch(int B, int O, int A, int M, int parts, std::size_t actor_params, std::size_t critic_params)
      : M(M),
        ret_n(B),
        val_n(B),
        X(O, M),
        Aa(A, M),
        MuOld(A, M),
        lp_old(M),
        advm(M),
        retm(M),
        valm(M),
        ga(parts, std::vector<float>(actor_params)),
        gc(parts, std::vector<float>(critic_params)),
        gls(parts, std::vector<double>(A)),
        sums(parts),
        g_actor(actor_params),
        g_critic(critic_params),
        g_ls(A) {}
  int M;
  std::vector<float> ret_n, val_n;  // value targets and old values, normalized, per sample
  Mat X, Aa, MuOld;                 // this minibatch's observations, actions, old means (columns)
  std::vector<float> lp_old, advm, retm, valm;
  std::vector<std::vector<float>> ga, gc;  // per part
  std::vector<std::vector<double>> gls;
  std::vector<PartSums> sums;
  std::vector<float> g_actor, g_critic, g_ls;  // reduced
  std::vector<float> spatial_sigma;            // the CAPS perturbation's std per (normalized) observation
  long update = 0;                             // minibatch update index: seeds the perturbations
};

void Ppo::value_targets(std::vector<float>& ret_n, std::vector<float>& val_n) {
  const int B = N_ * T_;
  float vmean = 0, vstd = 1;
  if (cfg_.normalize_value) {
    value_stats_.update(ret_.data(), B);
    vmean = value_stats_.mean(0);
    vstd = value_stats_.stddev(0);
  }
  for (int s = 0; s < B; ++s) {
    ret_n[s] = (ret_[s] - vmean) / vstd;
    val_n[s] = (val_[s] - vmean) / vstd;
  }
}

void Ppo::part_gradients(int p, int parts, const std::vector<int>& perm, int mb, const std::vector<float>& old_log_std,
                         Minibatch& b) {
  const int M = b.M;
  int b0, e0;
  split_range(M, parts, p, b0, e0);
  // Gather this part's columns of the minibatch (random reads; each part its own columns).
  for (int c = b0; c < e0; ++c) {
    const int s = perm[static_cast<std::size_t>(mb) * M + c];
    for (int k = 0; k < O_; ++k) b.X(k, c) = obs_[static_cast<std::size_t>(s) * O_ + k];
    for (int j = 0; j < A_; ++j) {
      b.Aa(j, c) = act_[static_cast<std::size_t>(s) * A_ + j];
      b.MuOld(j, c) = mu_[static_cast<std::size_t>(s) * A_ + j];
    }
    b.lp_old[c] = logp_[s];
    b.advm[c] = adv_[s];
    b.retm[c] = b.ret_n[s];
    b.valm[c] = b.val_n[s];
  }
  std::fill(b.ga[p].begin(), b.ga[p].end(), 0.f);
  std::fill(b.gc[p].begin(), b.gc[p].end(), 0.f);
  std::fill(b.gls[p].begin(), b.gls[p].end(), 0.0);
  b.sums[p] = Minibatch::PartSums{};
  // Cache-sized column chunks (activations stay in L2); gradients accumulate across chunks.
  constexpr int kChunk = 512;
  for (int c0 = b0; c0 < e0; c0 += kChunk) {
    const int e = std::min(c0 + kChunk, e0);
    const int m = e - c0;
    auto t0 = Clock::now();
    const Mat& mu = actor_.forward(b.X.middleCols(c0, m), caches_[2 * p]);
    const Mat& v = critic_.forward(b.X.middleCols(c0, m), caches_[2 * p + 1]);
    b.sums[p].t_fwd += seconds_since(t0);
    Mat dmu(A_, m), dv(1, m);
    const PpoChunk chunk{mu,
                         v,
                         b.Aa.middleCols(c0, m),
                         b.MuOld.middleCols(c0, m),
                         b.lp_old.data() + c0,
                         b.advm.data() + c0,
                         b.retm.data() + c0,
                         b.valm.data() + c0};
    PpoLossSums ls;
    ppo_chunk_loss(cfg_, M, log_std_, old_log_std, chunk, dmu, dv, b.gls[p].data(), ls);
    b.sums[p].pg += ls.pg;
    b.sums[p].vl += ls.vl;
    b.sums[p].kl += ls.kl;
    if (cfg_.spatial_weight > 0) spatial_smoothness(p, parts, c0, mu, dmu, b);
    t0 = Clock::now();
    actor_.backward(caches_[2 * p], dmu, b.ga[p].data());
    critic_.backward(caches_[2 * p + 1], dv, b.gc[p].data());
    b.sums[p].t_bwd += seconds_since(t0);
  }
}

double spatial_smoothness_loss(const Mlp& actor, const Mat& mu, const MatRef& Xp, float weight, int M,
                               Mlp::Cache& cache, Mat& dmu, float* grad) {
  const Mat diff = mu - actor.forward(Xp, cache);
  const float k = 2.f * weight / static_cast<float>(M);
  dmu += k * diff;
  actor.backward(cache, -k * diff, grad);
  return diff.squaredNorm();
}

void Ppo::spatial_smoothness(int p, int parts, int c0, const Mat& mu, Mat& dmu, Minibatch& b) {
  const int m = static_cast<int>(mu.cols());
  Mat Xp = b.X.middleCols(c0, m);
  // Seeded by (run, minibatch update, chunk start): a seeded run draws the same ones again.
  Rng rng(cfg_.seed ^ 0xCA95ull, static_cast<std::uint64_t>(b.update), static_cast<std::uint64_t>(c0));
  for (int c = 0; c < m; ++c)
    for (int k = 0; k < O_; ++k) Xp(k, c) += b.spatial_sigma[k] * static_cast<float>(rng.normal());
  b.sums[p].spatial +=
      spatial_smoothness_loss(actor_, mu, Xp, cfg_.spatial_weight, b.M, caches_[2 * parts + p], dmu, b.ga[p].data());
}

PpoLossSums Ppo::reduce_parts(Minibatch& b, IterationStats& st) const {
  std::fill(b.g_actor.begin(), b.g_actor.end(), 0.f);
  std::fill(b.g_critic.begin(), b.g_critic.end(), 0.f);
  PpoLossSums total;
  std::vector<double> gl(A_, 0.0);
  for (std::size_t p = 0; p < b.sums.size(); ++p) {
    for (std::size_t i = 0; i < b.g_actor.size(); ++i) b.g_actor[i] += b.ga[p][i];
    for (std::size_t i = 0; i < b.g_critic.size(); ++i) b.g_critic[i] += b.gc[p][i];
    for (int j = 0; j < A_; ++j) gl[j] += b.gls[p][j];
    total.pg += b.sums[p].pg;
    total.vl += b.sums[p].vl;
    total.kl += b.sums[p].kl;
    total.spatial += b.sums[p].spatial;
    if (p == 0) {
      st.t_train_forward += b.sums[p].t_fwd;
      st.t_train_backward += b.sums[p].t_bwd;
    }
  }
  for (int j = 0; j < A_; ++j) b.g_ls[j] = static_cast<float>(gl[j]) - cfg_.entropy_coef;
  return total;
}

void Ppo::apply_gradients(Minibatch& b, double kl) {
  if (cfg_.max_grad_norm > 0) clip_gradient_norm(cfg_.max_grad_norm, cfg_.learn_log_std, b.g_actor, b.g_critic, b.g_ls);
  actor_opt_.step(actor_.params(), b.g_actor, lr_);
  critic_opt_.step(critic_.params(), b.g_critic, lr_);
  if (cfg_.learn_log_std) log_std_opt_.step(log_std_, b.g_ls, lr_);
  if (cfg_.kl_adaptive) {
    if (kl > 2.0 * cfg_.kl_threshold)
      lr_ = std::max(cfg_.lr_min, lr_ / 1.5f);
    else if (kl < 0.5 * cfg_.kl_threshold)
      lr_ = std::min(cfg_.lr_max, lr_ * 1.5f);
  }
}

void Ppo::train(IterationStats& st) {
  const int B = N_ * T_;
  const int M = std::min(cfg_.minibatch_size, B);
  const int num_mb = std::max(1, B / M);
  const int parts = pool_.size();
  Minibatch b(B, O_, A_, M, parts, actor_.num_params(), critic_.num_params());
  value_targets(b.ret_n, b.val_n);
  if (cfg_.normalize_advantage) normalize_advantages(adv_);
  const std::vector<float> old_log_std = log_std_;
  if (cfg_.spatial_weight > 0) {
    b.spatial_sigma = cfg_.spatial_std;
    if (cfg_.normalize_obs)
      for (int k = 0; k < O_; ++k) b.spatial_sigma[k] *= obs_stats_.inv_std(k);
  }
  std::vector<int> perm(B);
  double pg_tot = 0, vl_tot = 0, kl_tot = 0, sp_tot = 0;
  int steps = 0;
  for (int epoch = 0; epoch < cfg_.mini_epochs; ++epoch) {
    shuffle_samples(perm, cfg_.seed, iteration_, epoch);
    for (int mb = 0; mb < num_mb; ++mb) {
      b.update = (iteration_ * cfg_.mini_epochs + epoch) * num_mb + mb;
      pool_.run(parts, [&](int p) { part_gradients(p, parts, perm, mb, old_log_std, b); });
      const PpoLossSums s = reduce_parts(b, st);  // fixed order
      const double kl = s.kl / M;
      apply_gradients(b, kl);
      pg_tot += s.pg / M;
      vl_tot += s.vl / M;
      kl_tot += kl;
      sp_tot += s.spatial / M;
      ++steps;
    }
  }
  st.policy_loss = pg_tot / steps;
  st.value_loss = vl_tot / steps;
  st.kl = kl_tot / steps;
  st.spatial_loss = sp_tot / steps;
  double ent = 0;
  for (float v : log_std_) ent += v + 0.5 * (1.0 + kLog2Pi);
  st.entropy = ent;
}

DenseNet Ppo::export_policy() const { return fold_observation_normalization(actor_, obs_stats_, cfg_.normalize_obs); }

void Ppo::save(const std::string& path) const {
  TrainerState s;
  s.actor = actor_;
  s.critic = critic_;
  s.log_std = log_std_;
  s.obs_stats = obs_stats_;
  s.value_stats = value_stats_;
  s.normalize_obs = cfg_.normalize_obs;
  s.actor_m = actor_opt_.m();
  s.actor_v = actor_opt_.v();
  s.critic_m = critic_opt_.m();
  s.critic_v = critic_opt_.v();
  s.adam_steps = actor_opt_.steps();
  s.lr = lr_;
  s.iteration = iteration_;
  s.env_steps = env_steps_;
  save_checkpoint(path, s);
}

void Ppo::load(const std::string& path) {
  TrainerState s = load_checkpoint(path);
  if (s.actor.sizes() != actor_.sizes() || s.critic.sizes() != critic_.sizes())
    throw std::runtime_error(path + ": checkpoint network sizes differ from the configuration");
  actor_ = s.actor;
  critic_ = s.critic;
  log_std_ = s.log_std;
  obs_stats_ = s.obs_stats;
  value_stats_ = s.value_stats;
  if (s.actor_m.size() == actor_.num_params()) {
    actor_opt_.m() = s.actor_m;
    actor_opt_.v() = s.actor_v;
    critic_opt_.m() = s.critic_m;
    critic_opt_.v() = s.critic_v;
    actor_opt_.set_steps(s.adam_steps);
    critic_opt_.set_steps(s.adam_steps);
  }
  lr_ = s.lr;
  iteration_ = s.iteration;
  env_steps_ = s.env_steps;
}

}  // namespace nnfc::learn
