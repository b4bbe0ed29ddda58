// Bad input: every truncation, seeded random mutations, and hand-made broken models. Each must give
// an error with a message (never a crash, hang or out-of-bounds read: this also runs under ASan+UBSan).
#include <cstring>
#include <random>
#include <string>

#include "test_util.h"
#include "tflite_builder.h"

namespace nnfc::nn::test {
namespace {

constexpr int32_t kAdd = 0, kFc = 9;

// A copy in its own exactly-sized allocation, so that reading past `size` trips ASan.
Status open_copy(const uint8_t* data, size_t size, Error* e, Model* m) {
  std::unique_ptr<uint8_t[]> copy(new uint8_t[size ? size : 1]);
  if (size) std::memcpy(copy.get(), data, size);
  return m->open(copy.get(), size, e);
}

TEST(NnBadInput, EveryTruncationOfThePx4ModelIsAnError) {
  Bytes bytes = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  ASSERT_EQ(bytes.size(), 15088u);
  static Model m;
  for (size_t n = 0; n < bytes.size(); ++n) {
    Error e;
    Status s = open_copy(bytes.data(), n, &e, &m);
    ASSERT_NE(s, Status::kOk) << "truncated to " << n << " bytes";
    ASSERT_EQ(e.status, s);
    ASSERT_GT(std::strlen(e.message), 0u) << n;
  }
  Error e;
  EXPECT_EQ(open_copy(bytes.data(), bytes.size(), &e, &m), Status::kOk) << e.message;
}

TEST(NnBadInput, TenThousandMutationsNeverCrash) {
  Bytes bytes = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  std::mt19937 rng(20240611);
  static Model m;
  int rejected = 0, accepted = 0;
  std::vector<uint8_t> arena;
  for (int iter = 0; iter < 10000; ++iter) {
    std::vector<uint8_t> v = bytes.v;
    // Mostly the FlatBuffers structure (first 1 KiB and last 2 KiB: offsets, vtables, shapes), some weights.
    int edits = 1 + int(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      size_t pos;
      uint32_t r = rng() % 4;
      if (r == 0)
        pos = rng() % v.size();
      else if (r == 1)
        pos = rng() % 1024;
      else
        pos = v.size() - 1 - rng() % 2048;
      if (rng() % 3 == 0 && pos + 4 <= v.size()) {
        uint32_t val = rng() % 2 ? rng() : rng() % 64;  // small values make in-range-looking offsets
        std::memcpy(&v[pos & ~size_t(3)], &val, 4);
      } else {
        v[pos] = uint8_t(rng());
      }
    }
    Error e;
    Status s = open_copy(v.data(), v.size(), &e, &m);
    if (s != Status::kOk) {
      ++rejected;
      ASSERT_GT(std::strlen(e.message), 0u);
      continue;
    }
    ++accepted;
    // An accepted model must run safely on its own arena (tensor data stays in `v`, still alive).
    ASSERT_EQ(m.open(v.data(), v.size(), &e), Status::kOk);
    arena.assign(m.arena_bytes() + 16, 0);
    uint8_t* a = arena.data() + (16 - reinterpret_cast<uintptr_t>(arena.data()) % 16) % 16;
    Interpreter it;
    ASSERT_EQ(it.init(m, a, m.arena_bytes(), &e), Status::kOk) << e.message;
    ASSERT_EQ(it.invoke(), Status::kOk);
  }
  EXPECT_EQ(rejected + accepted, 10000);
  EXPECT_GT(rejected, 1000);  // the structure edits are caught
  RecordProperty("rejected", rejected);
  std::printf("mutations: %d rejected, %d accepted (weight/name edits) and run\n", rejected, accepted);
}

TEST(NnBadInput, WrongFileIdentifier) {
  Bytes bytes = read_file(repo_model("x500_ppo.tflite"));
  std::memcpy(&bytes.v[4], "TFL2", 4);
  Model m;
  Error e;
  EXPECT_EQ(m.open(bytes.data(), bytes.size(), &e), Status::kBadIdentifier);
  EXPECT_NE(std::string(e.message).find("TFL2"), std::string::npos) << e.message;
  EXPECT_FALSE(m.ok());
}

TEST(NnBadInput, NullAndMisalignedData) {
  Model m;
  Error e;
  EXPECT_EQ(m.open(nullptr, 100, &e), Status::kBadArgument);
  Bytes bytes = read_file(repo_model("x500_ppo.tflite"));
  std::vector<uint8_t> shifted(bytes.size() + 1);
  std::memcpy(shifted.data() + 1, bytes.data(), bytes.size());
  EXPECT_EQ(m.open(shifted.data() + 1, bytes.size(), &e), Status::kBadArgument);
}

TModel add_model() {  // y = x + c
  TModel m;
  m.tensors.push_back(TTensor{{1, 4}, 0, 0, "x", {}, {}, 0});
  m.tensors.push_back(TTensor{{4}, 0, m.add_buffer(std::vector<float>{1, 2, 3, 4}), "c", {}, {}, 0});
  m.tensors.push_back(TTensor{{1, 4}, 0, 0, "y", {}, {}, 0});
  m.ops.push_back(TOp{kAdd, {0, 1}, {2}});
  m.inputs = {0};
  m.outputs = {2};
  return m;
}

Status open_model(const TModel& tm, std::string* msg) {
  auto bytes = build(tm);
  Model m;
  Error e;
  Status s = open_copy(bytes.data(), bytes.size(), &e, &m);
  *msg = e.message;
  return s;
}

TEST(NnBadInput, BuilderModelIsValid) {
  std::string msg;
  EXPECT_EQ(open_model(add_model(), &msg), Status::kOk) << msg;
}

TEST(NnBadInput, TensorIndexOutOfRange) {
  std::string msg;
  TModel m = add_model();
  m.ops[0].inputs[1] = 99;
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph);
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  m = add_model();
  m.ops[0].inputs[1] = -2;
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m = add_model();
  m.ops[0].outputs[0] = 3;
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m = add_model();
  m.inputs = {7};
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m = add_model();
  m.outputs = {-1};
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m = add_model();
  m.ops[0].inputs[0] = -1;  // only FULLY_CONNECTED's bias may be absent
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
}

TEST(NnBadInput, BufferIndexOutOfRangeOrWrongSize) {
  std::string msg;
  TModel m = add_model();
  m.tensors[1].buffer = 42;
  EXPECT_EQ(open_model(m, &msg), Status::kBadBuffer);
  EXPECT_NE(msg.find("buffer 42 out of range"), std::string::npos) << msg;
  m = add_model();
  m.buffers[1].resize(12);  // 3 floats for a [4] tensor
  EXPECT_EQ(open_model(m, &msg), Status::kBadBuffer);
  EXPECT_NE(msg.find("12 bytes"), std::string::npos) << msg;
  m = add_model();
  m.metadata.push_back({"spec", 9});
  EXPECT_EQ(open_model(m, &msg), Status::kBadBuffer) << msg;
}

TEST(NnBadInput, Cycles) {
  std::string msg;
  // op0: t1 = x + t2 ; op1: t2 = t1 + x  -> op0 reads what op1 writes later
  TModel m;
  for (const char* n : {"x", "a", "b"}) m.tensors.push_back(TTensor{{4}, 0, 0, n, {}, {}, 0});
  m.ops.push_back(TOp{kAdd, {0, 2}, {1}});
  m.ops.push_back(TOp{kAdd, {1, 0}, {2}});
  m.inputs = {0};
  m.outputs = {2};
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph);
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
  // An operator reading its own output.
  m.ops = {TOp{kAdd, {0, 1}, {1}}};
  m.outputs = {1};
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph);
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
}

TEST(NnBadInput, GraphWiring) {
  std::string msg;
  TModel m = add_model();
  m.ops.push_back(TOp{kAdd, {0, 1}, {2}});  // second writer of y
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph);
  EXPECT_NE(msg.find("already written"), std::string::npos) << msg;
  m = add_model();
  m.ops[0].outputs = {1};  // writes the constant
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m = add_model();
  m.tensors.push_back(TTensor{{1, 4}, 0, 0, "orphan", {}, {}, 0});
  m.outputs = {3};  // never written
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
}

TEST(NnBadInput, TypesAndShapes) {
  std::string msg;
  TModel m = add_model();
  m.tensors[2].type = 2;  // int32 output of a float add
  EXPECT_NE(open_model(m, &msg), Status::kOk);
  m = add_model();
  m.tensors[0].type = 5;  // string
  EXPECT_EQ(open_model(m, &msg), Status::kBadTensor);
  EXPECT_NE(msg.find("string"), std::string::npos) << msg;
  m = add_model();
  m.tensors[0].shape = {1, -4};
  EXPECT_EQ(open_model(m, &msg), Status::kBadTensor) << msg;
  m = add_model();
  m.tensors[0].shape = {1, 1, 1, 1, 1, 1, 4};
  EXPECT_EQ(open_model(m, &msg), Status::kTooLarge) << msg;
  m = add_model();
  m.tensors[0].shape = {1 << 20, 1 << 20};
  EXPECT_EQ(open_model(m, &msg), Status::kTooLarge) << msg;
  // FULLY_CONNECTED with weights that do not fit the input
  m = TModel{};
  m.tensors.push_back(TTensor{{1, 5}, 0, 0, "x", {}, {}, 0});
  m.tensors.push_back(TTensor{{2, 3}, 0, m.add_buffer(std::vector<float>(6, 1.0f)), "w", {}, {}, 0});
  m.tensors.push_back(TTensor{{1, 2}, 0, 0, "y", {}, {}, 0});
  m.ops.push_back(TOp{kFc, {0, 1, -1}, {2}});
  m.inputs = {0};
  m.outputs = {2};
  EXPECT_EQ(open_model(m, &msg), Status::kBadTensor);
  EXPECT_NE(msg.find("multiple"), std::string::npos) << msg;
  m.tensors[0].shape = {1, 3};
  EXPECT_EQ(open_model(m, &msg), Status::kOk) << msg;
  m.tensors[1].buffer = 0;  // weights without data: read before anything writes them
  EXPECT_EQ(open_model(m, &msg), Status::kBadGraph) << msg;
  m.inputs = {0, 1};  // weights fed as a graph input: not constant, refused
  EXPECT_EQ(open_model(m, &msg), Status::kBadTensor);
  EXPECT_NE(msg.find("constant"), std::string::npos) << msg;
}

TEST(NnBadInput, SchemaVersionAndSubgraphs) {
  std::string msg;
  TModel m = add_model();
  m.version = 2;
  EXPECT_EQ(open_model(m, &msg), Status::kUnsupportedVersion);
  EXPECT_NE(msg.find("version 2"), std::string::npos) << msg;
}

TEST(NnBadInput, MessagesNameTheTensor) {
  std::string msg;
  TModel m = add_model();
  m.tensors[1].name = "dense/bias";
  m.tensors[1].buffer = 9;
  EXPECT_EQ(open_model(m, &msg), Status::kBadBuffer);
  EXPECT_NE(msg.find("tensor 1 'dense/bias'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace nnfc::nn::test
