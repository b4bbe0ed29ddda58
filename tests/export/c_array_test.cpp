// C array output against the real `xxd -i`, and the generated source compiled into this test.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "export/c_array.h"
#include "export/tflite_reader.h"
#include "generated_model_c_array.h"  // built from models/x500_ppo.tflite by export_c_array_gen
#include "oracle.h"

namespace nnfc {
namespace {

const std::string kOwnPolicy = std::string(NNFC_SOURCE_DIR) + "/models/x500_ppo.tflite";  // nnfc's own

// What xxd prints, with our declarations in place of its two declaration lines.
std::string xxd_i(const std::string& dir, const std::string& file) {
  const std::string xxd = NNFC_XXD;
  if (xxd.empty()) throw std::runtime_error("xxd was not found at configure time: run scripts/setup.sh");
  std::string out, err;
  const int rc = test::run_command("cd '" + dir + "' && '" + xxd + "' -i '" + file + "'", &out, &err);
  if (rc != 0) throw std::runtime_error("xxd -i failed: " + err);
  return out;
}

TEST(CArray, IdentifierIsXxds) {
  EXPECT_EQ(exporter::c_identifier("model.tflite"), "model_tflite");
  EXPECT_EQ(exporter::c_identifier("models/x500-int8.tflite"), "models_x500_int8_tflite");
  EXPECT_EQ(exporter::c_identifier("1x.y-z"), "__1x_y_z");
}

TEST(CArray, BodyAndLengthEqualXxdByteForByte) {
  test::TempDir d;
  std::mt19937 rng(7);
  std::vector<std::vector<uint8_t>> files = {exporter::read_file(kOwnPolicy)};
  for (size_t n : {1, 11, 12, 13, 24, 25, 1000}) {
    std::vector<uint8_t> v(n);
    for (auto& b : v) b = static_cast<uint8_t>(rng());
    files.push_back(v);
  }
  for (size_t k = 0; k < files.size(); ++k) {
    const std::string file = "m" + std::to_string(k) + ".tflite";
    exporter::write_file(d.path(file), files[k]);
    const std::string name = exporter::c_identifier(file);
    const exporter::CArray arr = exporter::to_c_array(files[k], name, "m.h");
    // Same text as xxd's once its declarations are made alignas(16) const.
    const std::string xxd = xxd_i(d.path(""), file);
    std::string decl = "unsigned char ";
    decl.append(name).append("[] = {\n");
    std::string len = "unsigned int ";
    len.append(name).append("_len = ");
    const size_t body = xxd.find(decl), tail = xxd.find(len);
    ASSERT_EQ(body, 0u) << xxd.substr(0, 200);
    ASSERT_NE(tail, std::string::npos);
    std::string want = "alignas(16) const ";
    want.append(xxd, 0, tail).append("const ").append(xxd, tail, std::string::npos);
    const size_t at = arr.source.find("alignas(16) const unsigned char");
    ASSERT_NE(at, std::string::npos);
    EXPECT_EQ(arr.source.substr(at), want) << file;
  }
}

TEST(CArray, CompiledArrayHoldsTheFileAlignedTo16) {
  const auto file = exporter::read_file(kOwnPolicy);
  ASSERT_EQ(x500_ppo_tflite_len, file.size());
  EXPECT_EQ(reinterpret_cast<uintptr_t>(x500_ppo_tflite) % 16, 0u);
  EXPECT_TRUE(std::equal(file.begin(), file.end(), x500_ppo_tflite));
}

TEST(CArray, RejectsANameThatIsNotAnIdentifier) {
  const std::vector<uint8_t> v{1, 2, 3};
  EXPECT_THROW(exporter::to_c_array(v, "bad-name", "x.h"), std::invalid_argument);
  EXPECT_THROW(exporter::to_c_array(v, "", "x.h"), std::invalid_argument);
}

}  // namespace
}  // namespace nnfc
