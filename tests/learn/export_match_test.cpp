// The exported .tflite (run by the firmware nn engine) gives the training network's actions (1e-5).
#include <gtest/gtest.h>

#include <random>

#include "export/from_learn.h"
#include "export/tflite_writer.h"
#include "learn/checkpoint.h"
#include "learn/mlp.h"
#include "nn/nn.h"

using namespace nnfc;

TEST(ExportMatch, TfliteActionsEqualTrainingNetwork) {
  // A policy as PPO leaves it: actor + observation statistics, folded for export.
  std::mt19937_64 rng(21);
  learn::Mlp actor({15, 64, 32, 4}, learn::Activation::Relu, learn::Activation::None);
  actor.init(rng, 1.f);
  learn::RunningStats stats(15);
  std::normal_distribution<float> n(0.f, 1.f);
  std::vector<float> data(15 * 256);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = (1.f + (i % 15) * 0.3f) * n(rng) + 0.1f * (i % 15);
  stats.update(data.data(), 256);
  const learn::DenseNet net = learn::fold_observation_normalization(actor, stats, true);

  const auto bytes = exporter::write_tflite(exporter::from_dense_net(net));
  nn::Model model;
  nn::Error err;
  ASSERT_EQ(model.open(bytes.data(), bytes.size(), &err), nn::Status::kOk) << err.message;
  alignas(16) static std::uint8_t arena[64 * 1024];
  ASSERT_LE(model.arena_bytes(), sizeof arena);
  nn::Interpreter interp;
  ASSERT_EQ(interp.init(model, arena, sizeof arena, &err), nn::Status::kOk) << err.message;

  for (int s = 0; s < 200; ++s) {
    // Raw observations, normalized inside the training network's way: (x - mean) / std, then the actor.
    Eigen::Matrix<float, 15, 1> raw, norm;
    for (int k = 0; k < 15; ++k) {
      raw[k] = 2.f * n(rng);
      norm[k] = (raw[k] - stats.mean(k)) * stats.inv_std(k);
    }
    learn::Mlp::Cache cache;
    const learn::Mat& mu = actor.forward(learn::Mat(norm), cache);
    float* in = interp.input_f32(0);
    for (int k = 0; k < 15; ++k) in[k] = raw[k];
    ASSERT_EQ(interp.invoke(), nn::Status::kOk);
    const float* out = interp.output_f32(0);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(out[j], mu(j, 0), 1e-5f) << "sample " << s << " action " << j;
  }
}
