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
  EXPECT_THROW(exporter::write_px4_export(dir, exporter::write_tflite(net), {}, "tanh", 1.0), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir + "/control_net.cpp"));  // nothing written for a refused model
}

// PX4's thrust for action a under the exported parameters, computed here on its own: the module's
// command u (px4_motor_command, its formula), the output module's inversion of THR_MDL_FAC F (the root of
// F c^2 + (1 - F) c = u; none for F = 0), the vehicle's thrust curve.
double px4_chain_thrust(const exporter::Px4Motor& m, const exporter::Px4ActionMapping& p, double a) {
  const double u = exporter::px4_motor_command(a, p.thrust_coef, p.min_rpm, p.max_rpm);
  const double F = p.thr_mdl_fac, b = 1 - F;
  const double c = F > 1e-7 ? -b / (2 * F) + std::sqrt(b * b / (4 * F * F) + u / F) : u;
  const double f = m.thrust_curve;
  return m.max_thrust_n * (f * c * c + (1 - f) * c);
}

struct Residual {
  double worst = 0, rms = 0, hover = 0;
};
Residual residual(const exporter::PolicySpec& spec, const exporter::Px4Motor& m, const exporter::Px4ActionMapping& p) {
  Residual r;
  for (int i = 0; i <= 200; ++i) {  // independently sampled
    const double a = -1 + i / 100.0;
    const double e = px4_chain_thrust(m, p, a) - (a + 1) / 2 * spec.thrust_max_n;
    r.worst = std::max(r.worst, std::fabs(e));
    r.rms += e * e / 201;
  }
  r.rms = std::sqrt(r.rms);
  const double ah = 2 * m.hover_thrust_n / spec.thrust_max_n - 1;
  r.hover = px4_chain_thrust(m, p, ah) - m.hover_thrust_n;
  return r;
}

void expect_within_limits(const exporter::Px4ActionMapping& p) {
  EXPECT_GE(p.thrust_coef, 2 * exporter::kPx4ThrustCoefMin);  // well inside, not at a limit
  EXPECT_LE(p.thrust_coef, 0.9 * exporter::kPx4ThrustCoefMax);
  EXPECT_GE(p.min_rpm, 0);
  EXPECT_GT(p.max_rpm, p.min_rpm);
  EXPECT_LE(p.max_rpm, exporter::kPx4RpmMax);
  EXPECT_GE(p.thr_mdl_fac, 0.0);
  EXPECT_LE(p.thr_mdl_fac, 1.0);
}

TEST(Px4Export, FitReproducesNewtonsAsPx4ComputesThem) {
  const exporter::PolicySpec spec = exporter::x500_policy_spec();  // 0..8 N
  // Thrust with the square of the command (the x500 here and PX4's gz x500): exact with THR_MDL_FAC 0.8
  // (the output module undoes the module's 0.8 x^2 + 0.2 x) and MC_NN_MIN_RPM 0; before, without
  // THR_MDL_FAC in the model of PX4's chain, the fit was off by 1.279 N at worst, -1.19 N at hover.
  const exporter::Px4Motor x500{20.0, 1530.0 * 60 / (2 * M_PI), 1.0, 1.656 * 9.80665 / 4};
  const auto p = exporter::fit_px4_action_mapping(spec, x500);
  expect_within_limits(p);
  EXPECT_NEAR(p.thr_mdl_fac, 0.8, 1e-3);
  const Residual r = residual(spec, x500, p);
  EXPECT_LT(r.worst, 0.001);
  EXPECT_LT(std::fabs(r.hover), 0.001);
  EXPECT_NEAR(r.worst, p.worst_error_n, 0.005);
  EXPECT_NEAR(r.hover, p.hover_error_n, 1e-6);
  // Thrust linear in the command: no exact form; least squares, hover held (THR_MDL_FAC 0 here).
  const exporter::Px4Motor linear{20.0, 15000, 0.0, 4.0};
  const auto q = exporter::fit_px4_action_mapping(spec, linear);
  expect_within_limits(q);
  const Residual rl = residual(spec, linear, q);
  EXPECT_LT(rl.worst, 0.16);  // 0.148 N, at action -0.96 (below MC_NN_MIN_RPM's share the motor idles)
  EXPECT_LT(rl.rms, 0.045);   // 0.039 N
  EXPECT_LT(std::fabs(rl.hover), 0.002);
  // A thrust floor has no term in the module's a + 1 law.
  exporter::PolicySpec floor = spec;
  floor.thrust_min_n = 1;
  EXPECT_THROW(exporter::fit_px4_action_mapping(floor, x500), std::invalid_argument);
}

TEST(Px4Export, WritesTheModulesFilesWithTheModelBytes) {
  const auto model = shipped_x500();
  const std::string dir = testing::TempDir() + "/px4_export";
  exporter::Px4ActionMapping p;
  p.thrust_coef = 4.5, p.min_rpm = 10, p.max_rpm = 15000, p.thr_mdl_fac = 0.8;
  exporter::write_px4_export(dir, model, p, "test", 1.0);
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
  EXPECT_NE(q.str().find("1\t1\tTHR_MDL_FAC\t0.8000\t9"), std::string::npos);
  auto readme = [&] {
    std::ifstream f(dir + "/README.md");
    std::stringstream r;
    r << f.rdbuf();
    return r.str();
  };
  EXPECT_EQ(readme().find("leaning into"), std::string::npos) << "no spec, nothing said";
  // A policy trained leaning into the wind: PX4's module has no such input, and the README says so.
  exporter::PolicySpec spec = exporter::x500_policy_spec();
  exporter::write_px4_export(dir, model, p, "test", 1.0, &spec);
  EXPECT_EQ(readme().find("leaning into"), std::string::npos) << "a policy that declares neither";
  spec.extf_k = 10;
  spec.extf_tilt = 0.5;
  exporter::write_px4_export(dir, model, p, "test", 1.0, &spec);
  EXPECT_NE(readme().find("(nnfc_policy metadata: extf_k 10, extf_tilt 0.5):"), std::string::npos) << readme();
}

}  // namespace
}  // namespace nnfc
