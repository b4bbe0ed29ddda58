// The PX4 X500 policy (converted by the real TFLite converter) quantized to int8 by export/: the worst
// action error of int8 against float over 10,000 random observations, in the real TFLite interpreter,
// in TFLite's integer arithmetic (export/quantize.h) and in nnfc's engine when it is built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "oracle.h"
#if NNFC_TEST_HAVE_NN
#include "nn_runner.h"
#endif

namespace nnfc {
namespace {

// Observations over the policy spec's envelope (position error, velocity, rates uniform in their
// ranges), with the rotation part taken from a uniformly random attitude so it is a real rotation.
std::vector<std::vector<float>> observations(const exporter::PolicySpec& spec, int count, unsigned seed,
                                             double envelope = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  std::vector<std::vector<float>> out;
  for (int k = 0; k < count; ++k) {
    std::vector<float> x(15);
    for (int i : {0, 1, 2, 9, 10, 11, 12, 13, 14}) {
      std::uniform_real_distribution<double> u(envelope * spec.observation[i].min, envelope * spec.observation[i].max);
      x[i] = static_cast<float>(u(rng));
    }
    double w = n01(rng), a = n01(rng), b = n01(rng), c = n01(rng);
    const double norm = std::sqrt(w * w + a * a + b * b + c * c);
    w /= norm, a /= norm, b /= norm, c /= norm;
    const double r[6] = {1 - 2 * (b * b + c * c), 2 * (a * b - w * c),     2 * (a * c + w * b),
                         2 * (a * b + w * c),     1 - 2 * (a * a + c * c), 2 * (b * c - w * a)};
    for (int i = 0; i < 6; ++i) x[3 + i] = static_cast<float>(r[i]);
    out.push_back(x);
  }
  return out;
}

struct ErrorStats {
  double worst = 0, worst_clipped = 0, sum = 0, sum_clipped = 0;
  size_t n = 0;
  void add(double q, double f) {
    const double e = std::fabs(q - f);
    worst = std::max(worst, e);
    worst_clipped = std::max(worst_clipped, std::fabs(std::clamp(q, -1.0, 1.0) - std::clamp(f, -1.0, 1.0)));
    sum += e;
    sum_clipped += std::fabs(std::clamp(q, -1.0, 1.0) - std::clamp(f, -1.0, 1.0));
    ++n;
  }
  void print(const char* engine) const {
    std::printf(
        "  X500 int8 vs float, %-30s worst |da| %.4f, mean %.5f; clipped to [-1,1]: worst %.4f (%.3f N), mean %.5f; "
        "%zu actions\n",
        engine, worst, sum / double(n), worst_clipped, worst_clipped * 4.0, sum_clipped / double(n), n);
  }
};

TEST(X500Int8, WorstActionErrorOver10000Observations) {
  const std::string path = std::string(NNFC_TESTDATA) + "/tflite/px4_x500_e2e_15088.tflite";
  exporter::Network net = exporter::network_from_tflite(exporter::read_file(path), path);
  net.policy = exporter::x500_policy_spec();
  ASSERT_EQ(net.layers.size(), 3u);

  const auto calibration = observations(*net.policy, 2000, 1);
  const exporter::QuantizedNetwork q = exporter::quantize(net, calibration);
  const auto model = exporter::write_tflite(q);
  const auto obs = observations(*net.policy, 10000, 2);

  std::vector<std::vector<double>> obs_d;
  for (const auto& x : obs) obs_d.emplace_back(x.begin(), x.end());
  const auto tflite = test::run_tflite_oracle(model, obs_d);

  const auto tflite_float = test::run_tflite_oracle(path, obs_d);
#if NNFC_TEST_HAVE_NN
  const auto nn = test::run_nn(model, obs_d);
  ErrorStats nn_err;
#endif
  ErrorStats ref_err, tfl_err;
  double float_diff = 0, engines_lsb = 0, range = 0;
  const double lsb = q.output().scale;
  for (size_t s = 0; s < obs.size(); ++s) {
    const auto f = exporter::evaluate(net, obs[s]);
    const auto r = exporter::evaluate_quantized(q, obs[s]);
    for (size_t i = 0; i < 4; ++i) {
      float_diff = std::max(float_diff, std::fabs(tflite_float[s][i] - f[i]));
      range = std::max(range, std::fabs(f[i]));
      ref_err.add(r[i], f[i]);
      tfl_err.add(tflite[s][i], f[i]);
      engines_lsb = std::max(engines_lsb, std::fabs(tflite[s][i] - r[i]) / lsb);
#if NNFC_TEST_HAVE_NN
      nn_err.add(nn[s][i], f[i]);
      engines_lsb = std::max(engines_lsb, std::fabs(nn[s][i] - tflite[s][i]) / lsb);
#endif
    }
  }
  std::printf("  X500: |float action| up to %.3f; int8 output LSB %.5f; calibration 2000 observations\n", range, lsb);
  ref_err.print("integer reference:");
  tfl_err.print("real TFLite (XNNPACK):");
#if NNFC_TEST_HAVE_NN
  nn_err.print("nnfc engine:");
#endif
  std::printf("  X500: engines differ by at most %.0f LSB; float model in TFLite vs double %.2g\n", engines_lsb,
              float_diff);
  EXPECT_LE(float_diff, 1e-5);     // our reader got the float weights right
  EXPECT_LE(engines_lsb, 4.0001);  // same int8 model, same answer up to rounding
  // Measured: worst 0.18 (0.71 N) after clipping, mean 0.014; bounds leave room for rounding changes only.
  EXPECT_LT(tfl_err.worst_clipped, 0.25);
  EXPECT_LT(tfl_err.sum_clipped / double(tfl_err.n), 0.02);
  EXPECT_GT(tfl_err.worst_clipped, 0.0);  // it is a different model: some error must show
}

}  // namespace
}  // namespace nnfc
