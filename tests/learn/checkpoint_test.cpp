// Checkpoint round trip, normalization folding, and clear errors on bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "learn/checkpoint.h"

using namespace nnfc::learn;

namespace {
std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nnfc_learn_" + name)).string();
}

TrainerState sample_state() {
  std::mt19937_64 rng(9);
  TrainerState s;
  s.actor = Mlp({15, 64, 32, 4}, Activation::Relu, Activation::None);
  s.actor.init(rng, 1.f);
  s.critic = Mlp({15, 16, 1}, Activation::Elu, Activation::None);
  s.critic.init(rng);
  s.log_std = {-0.1f, -0.2f, -0.3f, -0.4f};
  s.obs_stats = RunningStats(15);
  std::vector<float> data(15 * 50);
  std::normal_distribution<float> n(0.f, 1.f);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = 3.f * n(rng) + static_cast<float>(i % 15);
  s.obs_stats.update(data.data(), 50);
  s.value_stats = RunningStats(1);
  s.lr = 1e-3f;
  s.iteration = 12;
  s.env_steps = 12345;
  return s;
}
}  // namespace

TEST(Checkpoint, RoundTrip) {
  const auto path = tmp_path("roundtrip.ckpt");
  TrainerState s = sample_state();
  save_checkpoint(path, s);
  TrainerState r = load_checkpoint(path);
  EXPECT_EQ(r.actor.params(), s.actor.params());
  EXPECT_EQ(r.critic.params(), s.critic.params());
  EXPECT_EQ(r.actor.sizes(), s.actor.sizes());
  EXPECT_EQ(r.critic.hidden_activation(), Activation::Elu);
  EXPECT_EQ(r.log_std, s.log_std);
  EXPECT_EQ(r.obs_stats.raw_mean(), s.obs_stats.raw_mean());
  EXPECT_EQ(r.iteration, 12);
  EXPECT_EQ(r.env_steps, 12345);
  std::filesystem::remove(path);
}

TEST(Checkpoint, FoldedPolicyTakesRawObservations) {
  TrainerState s = sample_state();
  DenseNet folded = fold_observation_normalization(s.actor, s.obs_stats, true);
  DenseNet plain = s.actor.to_dense(true);
  std::vector<float> raw(15), norm(15);
  for (int k = 0; k < 15; ++k) {
    raw[k] = 0.37f * k - 2.f;
    // Normalization written out independently of the code under test.
    const double m = s.obs_stats.raw_mean()[k], v = s.obs_stats.raw_var()[k];
    norm[k] = static_cast<float>((raw[k] - m) / std::sqrt(v + 1e-5));
  }
  auto a = folded(raw), b = plain(norm);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(a[j], b[j], 1e-5f);
}

TEST(Checkpoint, BadFilesGiveClearErrors) {
  EXPECT_THROW(load_checkpoint(tmp_path("does_not_exist.ckpt")), std::runtime_error);
  const auto path = tmp_path("garbage.ckpt");
  {
    std::ofstream f(path, std::ios::binary);
    f << "definitely not a checkpoint";
  }
  try {
    load_checkpoint(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos);
  }
  // Truncated real checkpoint.
  save_checkpoint(path, sample_state());
  std::filesystem::resize_file(path, 200);
  EXPECT_THROW(load_policy(path), std::runtime_error);
  std::filesystem::remove(path);
}
