// Writes small int8 models (ADD/SUB/MUL with broadcasting, TANH, LOGISTIC) with odd scales and zero
// points into a folder, for nn_oracle_test.sh to run in nnfc and in real TFLite (tests/oracles).
#include <cstdio>
#include <fstream>
#include <string>

#include "tflite_builder.h"

using namespace nnfc::nn::test;

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  auto save = [&](const std::string& name, const TModel& m) {
    auto bytes = build(m);
    std::ofstream(dir + "/" + name + ".tflite", std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  };
  const int32_t codes[] = {0, 41, 18};
  const uint8_t opts[] = {11, 28, 21};
  const char* names[] = {"add8", "sub8", "mul8"};
  for (int k = 0; k < 3; ++k) {
    TModel m;
    int a = m.add_tensor(TTensor{{2, 8}, 9, 0, "a", {0.0371f}, {-7}, 0});
    std::vector<int8_t> bv;
    for (int i = 0; i < 8; ++i) bv.push_back(int8_t(i * 29 - 100));
    int c = m.add_tensor(TTensor{{8}, 9, m.add_buffer(bv), "b", {0.0213f}, {5}, 0});
    int y = m.add_tensor(TTensor{{2, 8}, 9, 0, "y", {k == 2 ? 0.0173f : 0.0519f}, {-3}, 0});
    TOp op{codes[k], {a, c}, {y}};
    op.options_type = opts[k];
    op.activation = k == 0 ? 1 : 0;  // ADD with fused RELU
    op.version = 2;
    m.ops.push_back(op);
    m.inputs = {a};
    m.outputs = {y};
    save(names[k], m);
  }
  for (int32_t code : {28, 14}) {  // TANH, LOGISTIC with TFLite's fixed int8 output scales
    TModel m;
    int x = m.add_tensor(TTensor{{16}, 9, 0, "x", {0.0413f}, {9}, 0});
    int y = code == 28 ? m.add_tensor(TTensor{{16}, 9, 0, "y", {1.0f / 128}, {0}, 0})
                       : m.add_tensor(TTensor{{16}, 9, 0, "y", {1.0f / 256}, {-128}, 0});
    TOp op{code, {x}, {y}};
    op.version = 2;
    m.ops.push_back(op);
    m.inputs = {x};
    m.outputs = {y};
    save(code == 28 ? "tanh8" : "logistic8", m);
  }
  return 0;
}
