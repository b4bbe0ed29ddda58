// `nnfc export --px4`: what PX4's mc_nn_control compiles and how it maps actions to motors
// (export/px4_export.h has the module's facts).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "export/policy_spec.h"
#include "export/px4_export.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "test_networks.h"

namespace nnfc {
namespace {

std::vector<uint8_t> shipped_x500() {
  const std::string path = std::string(NNFC_SOURCE_DIR) + "/models/x500_ppo.tflite";
  return exporter::write_tflite(exporter::network_from_tflite(exporter::read_file(path), path));
}

TEST(Px4Export, ShippedPolicyUsesOnlyTheModulesOps) {
  const auto model = shipped_x500();
  EXPECT_TRUE(exporter::px4_incompatibilities(model).empty());
  for (int32_t op : exporter::summarize_graph(model).ops)
    EXPECT_TRUE(op == 9 || op == 19 || op == 0) << "operator code " << op;  // FULLY_CONNECTED, RELU, ADD
}

TEST(Px4Export, RefusesWhatTheModuleCannotRun) {
  // A tanh layer (TANH is not registered) and an int8 model (QUANTIZE, int8 tensors).
  exporter::Network net =
      test::random_network(15, {{8, exporter::Activation::Tanh}, {4, exporter::Activation::None}}, 7);
  const auto why = exporter::px4_incompatibilities(exporter::write_tflite(net));
  ASSERT_EQ(why.size(), 1u);
  EXPECT_NE(why[0].find("TANH"), std::string::npos) << why[0];
  const std::string dir = testing::TempDir() + "/px4_refused";
  EXPECT_THROW(exporter::write_px4_export(dir, exporter::write_tflite(net), {}, "tanh"), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir + "/control_net.cpp"));  // nothing written for a refused model
}

TEST(Px4Export, FitReproducesNewtonsAsTheModuleComputesThem) {
  const exporter::PolicySpec spec = exporter::x500_policy_spec();  // 0..8 N
  // Rotor speed following the command (the x500 here and PX4's gz x500): the module's fixed polynomial
  // cannot match it; the best worst-case error, found by a brute-force grid, is 1.279 N.
  const exporter::Px4Motor x500{20.0, 1530.0 * 60 / (2 * M_PI), 1.0, 1.656 * 9.80665 / 4};
  const auto p = exporter::fit_px4_action_mapping(spec, x500);
  EXPECT_LT(p.worst_error_n, 1.30);
  EXPECT_GE(p.thrust_coef, exporter::kPx4ThrustCoefMin);
  EXPECT_LE(p.thrust_coef, exporter::kPx4ThrustCoefMax);
  EXPECT_GE(p.min_rpm, 0);
  double worst = 0;
  for (int i = 0; i <= 200; ++i) {  // the module's formula with the written integers, independently sampled
    const double a = -1 + i / 100.0;
    const double t = exporter::motor_thrust(x500, exporter::px4_motor_command(a, p.thrust_coef, p.min_rpm, p.max_rpm));
    worst = std::max(worst, std::fabs(t - 4 * (a + 1)));
  }
  EXPECT_NEAR(worst, p.worst_error_n, 0.02);
  // Thrust linear in the command: the polynomial nearly is the right inverse; grid optimum 0.111 N.
  const exporter::Px4Motor linear{20.0, 15000, 0.0, 4.0};
  EXPECT_LT(exporter::fit_px4_action_mapping(spec, linear).worst_error_n, 0.12);
  // A thrust floor has no term in the module's a + 1 law.
  exporter::PolicySpec floor = spec;
  floor.thrust_min_n = 1;
  EXPECT_THROW(exporter::fit_px4_action_mapping(floor, x500), std::invalid_argument);
}

TEST(Px4Export, WritesTheModulesFilesWithTheModelBytes) {
  const auto model = shipped_x500();
  const std::string dir = testing::TempDir() + "/px4_export";
  exporter::Px4ActionMapping p;
  p.thrust_coef = 4.5, p.min_rpm = 10, p.max_rpm = 15000;
  exporter::write_px4_export(dir, model, p, "test");
  std::ifstream hpp(dir + "/control_net.hpp"), cpp(dir + "/control_net.cpp"), params(dir + "/nnfc_policy.params");
  std::stringstream h, c, q;
  h << hpp.rdbuf(), c << cpp.rdbuf(), q << params.rdbuf();
  EXPECT_NE(h.str().find("constexpr unsigned int control_net_tflite_size = " + std::to_string(model.size()) + ";"),
            std::string::npos);
  EXPECT_NE(c.str().find("const unsigned char control_net_tflite[] = {"), std::string::npos);
  std::vector<uint8_t> back;  // the array's bytes, parsed back
  for (size_t at = c.str().find("0x"); at != std::string::npos; at = c.str().find("0x", at + 2))
    back.push_back(static_cast<uint8_t>(std::stoul(c.str().substr(at + 2, 2), nullptr, 16)));
  EXPECT_EQ(back, model);
  EXPECT_NE(q.str().find("1\t1\tMC_NN_THRST_COEF\t4.500000\t9"), std::string::npos) << q.str();
  EXPECT_NE(q.str().find("1\t1\tMC_NN_MIN_RPM\t10\t6"), std::string::npos);
  EXPECT_NE(q.str().find("1\t1\tMC_NN_MAX_RPM\t15000\t6"), std::string::npos);
}

}  // namespace
}  // namespace nnfc
