// PPO learns a small control problem: a 1-D double integrator brought to rest at the origin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "learn/ppo.h"

using namespace nnfc::learn;

namespace {

constexpr float kDt = 0.05f;
constexpr int kSteps = 100;

struct Integrator {
  float x = 0, v = 0;
  // Returns the reward for applying force a (clipped to [-1, 1]) for one step.
  float step(float a) {
    a = std::clamp(a, -1.f, 1.f);
    v += a * kDt;
    x += v * kDt;
    return -(x * x + 0.1f * v * v + 0.01f * a * a);
  }
};

class IntegratorEnv : public VecEnv {
 public:
  explicit IntegratorEnv(int n) : s_(n), t_(n, 0), rng_(1) {}
  int num_envs() const override { return static_cast<int>(s_.size()); }
  int obs_size() const override { return 2; }
  int action_size() const override { return 1; }
  void reset(std::uint64_t seed, float* obs) override {
    rng_.seed(seed);
    for (int i = 0; i < num_envs(); ++i) start(i, obs);
  }
  void step(const float* a, float* obs, float* r, std::uint8_t* done, std::uint8_t* timeout) override {
    for (int i = 0; i < num_envs(); ++i) {
      r[i] = s_[i].step(a[i]);
      ++t_[i];
      // Failure ends the episode with a penalty worth more than any remaining cost, so crashing never pays.
      const bool fail = std::abs(s_[i].x) > 3.f;
      if (fail) r[i] -= 100.f;
      timeout[i] = !fail && t_[i] >= kSteps;
      done[i] = fail || timeout[i];
      if (done[i])
        start(i, obs);
      else
        write(i, obs);
    }
  }

 private:
  void start(int i, float* obs) {
    s_[i].x = rng_.uniform(-1.f, 1.f);
    s_[i].v = rng_.uniform(-1.f, 1.f);
    t_[i] = 0;
    write(i, obs);
  }
  void write(int i, float* obs) {
    obs[2 * i] = s_[i].x;
    obs[2 * i + 1] = s_[i].v;
  }
  std::vector<Integrator> s_;
  std::vector<int> t_;
  Rng rng_;
};

// Mean return of a policy over fixed start states.
template <class Policy>
double evaluate(Policy&& policy) {
  double total = 0;
  int n = 0;
  for (float x0 : {-0.9f, -0.5f, 0.3f, 0.8f})
    for (float v0 : {-0.8f, 0.f, 0.7f}) {
      Integrator s{x0, v0};
      for (int t = 0; t < kSteps; ++t) total += s.step(policy(s.x, s.v));
      ++n;
    }
  return total / n;
}

PpoConfig small_config() {
  PpoConfig c;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.activation = Activation::Tanh;
  c.horizon = 32;
  c.mini_epochs = 4;
  c.minibatch_size = 1024;
  c.lr = 1e-3f;
  c.init_log_std = -0.5f;
  c.threads = 2;
  c.seed = 11;
  return c;
}

}  // namespace

TEST(Ppo, LearnsDoubleIntegrator) {
  IntegratorEnv env(128);
  Ppo ppo(env, small_config());
  const double zero = evaluate([](float, float) { return 0.f; });
  // Hand-tuned PD controller as a reference of what "solved" means here.
  const double pd = evaluate([](float x, float v) { return -3.f * x - 2.5f * v; });
  for (int it = 0; it < 60; ++it) {
    auto s = ppo.iterate();
    if (getenv("NNFC_DEBUG"))
      std::printf("%ld ret %.2f len %.1f kl %.4f lr %.2e pg %.4f vl %.4f std %.3f\n", s.iteration, s.mean_return,
                  s.mean_length, s.kl, s.lr, s.policy_loss, s.value_loss, s.mean_std);
  }
  const DenseNet policy = ppo.export_policy();
  const double learned = evaluate([&](float x, float v) { return policy({x, v})[0]; });
  RecordProperty("zero", std::to_string(zero));
  RecordProperty("pd", std::to_string(pd));
  RecordProperty("learned", std::to_string(learned));
  std::printf("zero-action return %.3f, PD %.3f, learned %.3f\n", zero, pd, learned);
  // Must close nearly all of the gap between doing nothing and the PD controller.
  EXPECT_GT(learned, zero + 0.95 * (pd - zero));
}

TEST(Ppo, DeterministicForSeed) {
  auto run = [] {
    IntegratorEnv env(64);
    PpoConfig c = small_config();
    c.minibatch_size = 512;
    Ppo ppo(env, c);
    for (int it = 0; it < 3; ++it) ppo.iterate();
    return ppo.actor().params();
  };
  EXPECT_EQ(run(), run());
}

TEST(Ppo, RejectsBadConfig) {
  IntegratorEnv env(4);
  PpoConfig c = small_config();
  c.horizon = 0;
  EXPECT_THROW(Ppo(env, c), std::invalid_argument);
  c = small_config();
  c.spatial_weight = 1.f;
  c.spatial_std = {0.1f};  // one std for two observations
  EXPECT_THROW(Ppo(env, c), std::invalid_argument);
}

// CAPS's spatial term makes the mean action follow small input changes less: the policy's slope over the
// region the starts cover is a fraction of the one trained without it, from the same seed.
TEST(Ppo, SpatialSmoothnessFlattensThePolicy) {
  auto train = [](float weight, double* spatial_loss) {
    IntegratorEnv env(128);
    PpoConfig c = small_config();
    c.spatial_weight = weight;
    c.spatial_std = {0.2f, 0.2f};
    Ppo ppo(env, c);
    for (int it = 0; it < 30; ++it) *spatial_loss = ppo.iterate().spatial_loss;
    return ppo.export_policy();
  };
  auto slope = [](const DenseNet& p) {  // mean |d mu| over a grid for a 0.05 step in x and in v
    double sum = 0;
    int n = 0;
    for (float x = -0.8f; x <= 0.8f; x += 0.2f)
      for (float v = -0.8f; v <= 0.8f; v += 0.2f) {
        const float mu = p({x, v})[0];
        sum += std::abs(p({x + 0.05f, v})[0] - mu) + std::abs(p({x, v + 0.05f})[0] - mu);
        n += 2;
      }
    return sum / n;
  };
  double loss_off = -1, loss_on = -1;
  const double off = slope(train(0.f, &loss_off)), on = slope(train(20.f, &loss_on));
  std::printf("slope per 0.05: without %.4f, with the spatial term %.4f (its loss %.5f)\n", off, on, loss_on);
  EXPECT_EQ(loss_off, 0.0);
  EXPECT_GT(loss_on, 0.0);
  EXPECT_LT(on, 0.5 * off);
}
