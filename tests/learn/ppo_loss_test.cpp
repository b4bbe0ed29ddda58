// PPO's loss and gradient on a fixed, seeded minibatch, against an independent double-precision
// reference of the objective (Schulman et al. 2017, with rl_games' value clipping and soft action
// bound) and its finite differences. Any change to the objective (the ratio clip, the advantage sign,
// the value clip, the scaling) moves these numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "learn/ppo.h"

namespace nnfc::learn {
namespace {

constexpr int A = 4, m = 64;

struct Batch {
  Mat mu{A, m}, v{1, m}, act{A, m}, mu_old{A, m};
  std::vector<float> logp_old, adv, ret, v_old;
  std::vector<float> log_std, old_log_std;
};

double gauss_logp(const Mat& act, const Mat& mu, int s, const std::vector<double>& ls) {
  double lp = 0;
  for (int j = 0; j < A; ++j) {
    const double d = double(act(j, s)) - double(mu(j, s));
    lp += -0.5 * d * d * std::exp(-2 * ls[j]) - ls[j] - 0.5 * std::log(2 * M_PI);
  }
  return lp;
}

Batch make_batch(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n01(0.f, 1.f);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Batch b;
  b.log_std = {-0.6f, -0.5f, -0.4f, -0.7f};
  b.old_log_std = {-0.55f, -0.5f, -0.45f, -0.6f};
  std::vector<double> ols(b.old_log_std.begin(), b.old_log_std.end());
  for (int s = 0; s < m; ++s) {
    for (int j = 0; j < A; ++j) {
      b.mu_old(j, s) = 0.8f * u(rng);
      b.act(j, s) = b.mu_old(j, s) + std::exp(b.old_log_std[j]) * n01(rng);
      // The new mean moved by up to +-0.4: ratios from about 0.3 to 3, so both clip branches occur.
      b.mu(j, s) = b.mu_old(j, s) + 0.4f * u(rng);
    }
    if (s % 16 == 0) b.mu(0, s) = 1.3f;  // beyond the soft bound
    b.logp_old.push_back(static_cast<float>(gauss_logp(b.act, b.mu_old, s, ols)));
    b.adv.push_back(n01(rng));
    b.v_old.push_back(n01(rng));
    b.v(0, s) = b.v_old.back() + 0.5f * u(rng);
    b.ret.push_back(b.v_old.back() + n01(rng));
  }
  return b;
}

// The objective as written in the papers, in double: mean over the M samples of the minibatch.
double reference_loss(const PpoConfig& cfg, int M, const Batch& b, const Mat& mu, const Mat& v,
                      const std::vector<double>& ls) {
  double total = 0;
  for (int s = 0; s < m; ++s) {
    const double r = std::exp(gauss_logp(b.act, mu, s, ls) - b.logp_old[s]);
    const double A_ = b.adv[s];
    const double rc = std::min(std::max(r, 1.0 - cfg.clip), 1.0 + cfg.clip);
    double l = -std::min(r * A_, rc * A_);
    for (int j = 0; j < A; ++j) {
      const double x = mu(j, s);
      if (x > 1.1) l += cfg.bounds_coef * (x - 1.1) * (x - 1.1);
      if (x < -1.1) l += cfg.bounds_coef * (x + 1.1) * (x + 1.1);
    }
    const double vv = v(0, s), vo = b.v_old[s], R = b.ret[s];
    const double vcl = vo + std::min(std::max(vv - vo, -double(cfg.clip)), double(cfg.clip));
    const double vl = cfg.clip_value ? std::max((vv - R) * (vv - R), (vcl - R) * (vcl - R)) : (vv - R) * (vv - R);
    l += 0.5 * cfg.critic_coef * vl;
    total += l;
  }
  return total / M;
}

struct Result {
  Mat dmu, dv;
  std::vector<double> dls;
  PpoLossSums sums;
};

Result run(const PpoConfig& cfg, int M, const Batch& b) {
  Result r;
  r.dls.assign(A, 0.0);
  const PpoChunk c{b.mu, b.v, b.act, b.mu_old, b.logp_old.data(), b.adv.data(), b.ret.data(), b.v_old.data()};
  ppo_chunk_loss(cfg, M, b.log_std, b.old_log_std, c, r.dmu, r.dv, r.dls.data(), r.sums);
  return r;
}

PpoConfig config() {
  PpoConfig cfg;
  cfg.clip = 0.2f;
  cfg.critic_coef = 2.f;
  cfg.bounds_coef = 1e-2f;  // large enough to show in the gradient
  cfg.clip_value = true;
  return cfg;
}

TEST(PpoLoss, LossMatchesTheReferenceObjective) {
  const PpoConfig cfg = config();
  const Batch b = make_batch(7);
  const int M = 128;  // the chunk is half of its minibatch
  const Result r = run(cfg, M, b);
  std::vector<double> ls(b.log_std.begin(), b.log_std.end());
  // The sums exclude the bound term; rebuild it for the comparison.
  double bound = 0;
  for (int s = 0; s < m; ++s)
    for (int j = 0; j < A; ++j) {
      const double x = b.mu(j, s);
      if (std::abs(x) > 1.1) bound += cfg.bounds_coef * (std::abs(x) - 1.1) * (std::abs(x) - 1.1);
    }
  const double got = (r.sums.pg + bound + 0.5 * cfg.critic_coef * r.sums.vl) / M;
  EXPECT_NEAR(got, reference_loss(cfg, M, b, b.mu, b.v, ls), 1e-5);
  // Some samples are in each branch of the ratio clip, so the test sees the clip.
  int clipped = 0;
  for (int s = 0; s < m; ++s) {
    const double rr = std::exp(gauss_logp(b.act, b.mu, s, ls) - b.logp_old[s]);
    clipped += rr > 1 + cfg.clip || rr < 1 - cfg.clip;
  }
  EXPECT_GT(clipped, 8);
  EXPECT_LT(clipped, m - 8);
}

TEST(PpoLoss, GradientMatchesFiniteDifferences) {
  const PpoConfig cfg = config();
  const Batch b = make_batch(11);
  const int M = 64;
  const Result r = run(cfg, M, b);
  const std::vector<double> ls(b.log_std.begin(), b.log_std.end());
  const double h = 1e-3;
  int checked = 0;
  for (int s = 0; s < m; ++s) {
    for (int j = 0; j < A; ++j) {
      Mat up = b.mu, dn = b.mu;
      up(j, s) += static_cast<float>(h);
      dn(j, s) -= static_cast<float>(h);
      const double fd = (reference_loss(cfg, M, b, up, b.v, ls) - reference_loss(cfg, M, b, dn, b.v, ls)) / (2 * h);
      // Skip points where a clip boundary lies within the finite-difference step (the loss has a kink).
      const double one_side = (reference_loss(cfg, M, b, up, b.v, ls) - reference_loss(cfg, M, b, b.mu, b.v, ls)) / h;
      if (std::abs(one_side - fd) > 1e-3) continue;
      EXPECT_NEAR(r.dmu(j, s), fd, 2e-4) << "dmu(" << j << ", " << s << ")";
      ++checked;
    }
    Mat up = b.v, dn = b.v;
    up(0, s) += static_cast<float>(h);
    dn(0, s) -= static_cast<float>(h);
    const double fd = (reference_loss(cfg, M, b, b.mu, up, ls) - reference_loss(cfg, M, b, b.mu, dn, ls)) / (2 * h);
    EXPECT_NEAR(r.dv(0, s), fd, 2e-4) << "dv(" << s << ")";
  }
  EXPECT_GT(checked, A * m * 3 / 4);
  // log_std moves every sample's ratio at once: a step small enough that none crosses a clip boundary
  // (the reference is double, so this is still exact to many digits).
  const double hl = 1e-6;
  for (int j = 0; j < A; ++j) {
    std::vector<double> up = ls, dn = ls;
    up[j] += hl;
    dn[j] -= hl;
    const double fd = (reference_loss(cfg, M, b, b.mu, b.v, up) - reference_loss(cfg, M, b, b.mu, b.v, dn)) / (2 * hl);
    EXPECT_NEAR(r.dls[j], fd, 1e-3) << "dlog_std(" << j << ")";
  }
}

// The CAPS spatial term's parameter gradient (both branches through the shared actor) against central
// differences of w / M sum ||actor(X) - actor(Xp)||^2 in double.
TEST(PpoLoss, SpatialSmoothnessGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(5);
  Mlp actor({3, 8, 2}, Activation::Tanh, Activation::None);
  actor.init(rng, 1.f);
  std::normal_distribution<float> n(0.f, 1.f);
  Mat X(3, 6), Xp(3, 6);
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < 3; ++k) {
      X(k, c) = n(rng);
      Xp(k, c) = X(k, c) + 0.3f * n(rng);
    }
  const float w = 0.7f;
  const int M = 10;
  auto loss = [&](const Mlp& a) {
    Mlp::Cache c1, c2;
    const Mat d = a.forward(X, c1) - a.forward(Xp, c2);
    return static_cast<double>(w) / M * d.cast<double>().squaredNorm();
  };
  Mlp::Cache cx, cp;
  const Mat mu = actor.forward(X, cx);
  Mat dmu = Mat::Zero(2, 6);
  std::vector<float> grad(actor.num_params(), 0.f);
  const double sum = spatial_smoothness_loss(actor, mu, Xp, w, M, cp, dmu, grad.data());
  actor.backward(cx, dmu, grad.data());
  EXPECT_NEAR(w / M * sum, loss(actor), 1e-6);
  const double h = 1e-3;
  for (std::size_t i = 0; i < actor.num_params(); ++i) {
    Mlp up = actor, dn = actor;
    up.params()[i] += static_cast<float>(h);
    dn.params()[i] -= static_cast<float>(h);
    EXPECT_NEAR(grad[i], (loss(up) - loss(dn)) / (2 * h), 2e-3) << "parameter " << i;
  }
}

TEST(PpoLoss, ClipChangesTheGradient) {
  // The same batch with a wider clip: samples whose ratio lies in (1.2, 3) now pull on the policy.
  PpoConfig cfg = config();
  const Batch b = make_batch(7);
  const Result narrow = run(cfg, m, b);
  cfg.clip = 2.0f;
  const Result wide = run(cfg, m, b);
  EXPECT_GT((narrow.dmu - wide.dmu).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace nnfc::learn
