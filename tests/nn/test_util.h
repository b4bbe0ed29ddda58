// Shared helpers for the nn tests: reading test data, running a model once.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "nn/nn.h"

namespace nnfc::nn::test {

inline std::string testdata(const std::string& rel) { return std::string(NNFC_TESTDATA) + "/" + rel; }
// nnfc's own shipped models (models/), there in every clone.
inline std::string repo_model(const std::string& name) { return std::string(NNFC_SOURCE_DIR) + "/models/" + name; }

// Model bytes in 16-byte aligned storage (as in flash), without the trailing allocation slack that
// would hide out-of-bounds reads from ASan: the vector's data is exactly `size` bytes.
struct Bytes {
  std::vector<uint8_t> v;
  const uint8_t* data() const { return v.data(); }
  size_t size() const { return v.size(); }
};

inline Bytes read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << path;
  Bytes b;
  b.v.assign(std::istreambuf_iterator<char>(f), {});
  return b;
}

// An opened model with its interpreter and arena.
struct Runner {
  Model model;
  Interpreter interp;
  std::vector<uint8_t> arena_storage;
  Error error;
  Status open(const void* data, size_t size) {
    Status s = model.open(data, size, &error);
    if (s != Status::kOk) return s;
    arena_storage.assign(model.arena_bytes() + kArenaAlign, 0);
    uint8_t* a = arena_storage.data();
    a += (kArenaAlign - reinterpret_cast<uintptr_t>(a) % kArenaAlign) % kArenaAlign;
    return interp.init(model, a, model.arena_bytes(), &error);
  }
  std::vector<float> run_f32(const std::vector<float>& x) {
    float* in = interp.input_f32(0);
    EXPECT_NE(in, nullptr);
    if (!in) return {};
    EXPECT_EQ(x.size(), model.input(0).num_elements);
    for (size_t i = 0; i < x.size(); ++i) in[i] = x[i];
    EXPECT_EQ(interp.invoke(), Status::kOk);
    const float* out = interp.output_f32(0);
    return std::vector<float>(out, out + model.output(0).num_elements);
  }
};

}  // namespace nnfc::nn::test
