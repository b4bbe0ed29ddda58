// Small policies for the neural tests, written with export/ (the same .tflite path a trained policy
// takes), held in 16-byte aligned storage as the engine wants.
#pragma once
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "export/network.h"
#include "export/tflite_writer.h"

namespace nnfc::neural_test {

struct AlignedBlob {
  std::unique_ptr<uint8_t[]> storage;
  uint8_t* data = nullptr;
  size_t size = 0;
};

inline AlignedBlob aligned(const std::vector<uint8_t>& bytes) {
  AlignedBlob b;
  b.storage.reset(new uint8_t[bytes.size() + 16]);
  b.data = b.storage.get() + (16 - reinterpret_cast<uintptr_t>(b.storage.get()) % 16) % 16;
  std::memcpy(b.data, bytes.data(), bytes.size());
  b.size = bytes.size();
  return b;
}

inline AlignedBlob read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return aligned(bytes);
}

inline std::string px4_x500_policy_path() { return std::string(NNFC_TESTDATA) + "/tflite/px4_x500_e2e_15088.tflite"; }

// y = W x + b, one dense layer in -> out.
inline exporter::DenseLayer dense(int in, int out, std::vector<float> w, std::vector<float> b,
                                  exporter::Activation act = exporter::Activation::None) {
  exporter::DenseLayer l;
  l.in = in;
  l.out = out;
  l.weights = std::move(w);
  l.bias = std::move(b);
  l.act = act;
  return l;
}

// 15 -> 4, constant actions (zero weights, bias = actions).
inline AlignedBlob constant_policy(const std::vector<float>& actions, const exporter::PolicySpec* spec = nullptr) {
  exporter::Network net;
  net.layers.push_back(dense(15, 4, std::vector<float>(60, 0.f), actions));
  if (spec) net.policy = *spec;
  return aligned(exporter::write_tflite(net));
}

// 15 -> 4, action i = observation[pick[i]] * scale: shows what the module fed the network.
inline AlignedBlob picking_policy(const int pick[4], float scale = 1.f) {
  std::vector<float> w(60, 0.f);
  for (int i = 0; i < 4; ++i) w[i * 15 + pick[i]] = scale;
  exporter::Network net;
  net.layers.push_back(dense(15, 4, w, {0, 0, 0, 0}));
  return aligned(exporter::write_tflite(net));
}

// Outputs NaN for every input: a first layer whose bias saturates near FLT_MAX, then +10 and -10 on the
// two copies, whose products overflow to +inf and -inf and sum to NaN.
inline AlignedBlob nan_policy() {
  exporter::Network net;
  net.layers.push_back(dense(15, 2, std::vector<float>(30, 0.f), {3e38f, 3e38f}, exporter::Activation::Relu));
  net.layers.push_back(dense(2, 4, {10, -10, 10, -10, 10, -10, 10, -10}, {0, 0, 0, 0}));
  return aligned(exporter::write_tflite(net));
}

inline AlignedBlob shaped_policy(int in, int out) {
  exporter::Network net;
  net.layers.push_back(dense(in, out, std::vector<float>(in * out, 0.f), std::vector<float>(out, 0.f)));
  return aligned(exporter::write_tflite(net));
}

}  // namespace nnfc::neural_test
