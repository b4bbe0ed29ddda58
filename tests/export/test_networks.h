// Random dense networks and inputs for the export tests.
#pragma once
#include <cmath>
#include <random>
#include <vector>

#include "export/network.h"

namespace nnfc::test {

struct LayerSpec {
  int out;
  exporter::Activation act;
};

// Weights ~ U(-1, 1) / sqrt(in) * gain, biases ~ U(-0.2, 0.2): activations stay O(1).
inline exporter::Network random_network(int in, const std::vector<LayerSpec>& layers, unsigned seed,
                                        double gain = 1.5) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  exporter::Network net;
  for (const LayerSpec& s : layers) {
    exporter::DenseLayer d;
    d.in = in;
    d.out = s.out;
    d.act = s.act;
    const float k = static_cast<float>(gain / std::sqrt(double(in)));
    for (int i = 0; i < d.in * d.out; ++i) d.weights.push_back(u(rng) * k);
    for (int i = 0; i < d.out; ++i) d.bias.push_back(0.2f * u(rng));
    net.layers.push_back(std::move(d));
    in = s.out;
  }
  return net;
}

inline std::vector<std::vector<float>> random_inputs(int size, int count, unsigned seed, float lo = -2, float hi = 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<std::vector<float>> out(count, std::vector<float>(size));
  for (auto& row : out)
    for (float& v : row) v = u(rng);
  return out;
}

inline std::vector<std::vector<double>> to_double(const std::vector<std::vector<float>>& rows) {
  std::vector<std::vector<double>> out;
  for (const auto& r : rows) out.emplace_back(r.begin(), r.end());
  return out;
}

}  // namespace nnfc::test
