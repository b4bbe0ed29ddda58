#include "export/px4_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/thrust_curve.h"
#include "export/c_array.h"
#include "export/tflite_reader.h"
#include "nn/types.h"

namespace nnfc::exporter {

namespace {

// nnfc's newtons for action a (CONVENTIONS.md).
double nnfc_thrust(const PolicySpec& spec, double a) {
  a = std::clamp(a, -1.0, 1.0);
  return (a + 1) / 2 * (spec.thrust_max_n - spec.thrust_min_n) + spec.thrust_min_n;
}

constexpr int kFitPoints = 401;  // actions over [-1, 1]

double thrust_error(const PolicySpec& spec, const Px4Motor& m, double alpha, double beta, double a) {
  const double x = std::clamp(alpha * std::sqrt(std::clamp(a, -1.0, 1.0) + 1) - beta, 0.0, 1.0);
  return motor_thrust(m, 0.8 * x * x + 0.2 * x) - nnfc_thrust(spec, a);
}

double hover_action(const PolicySpec& spec, const Px4Motor& m) {
  return 2 * (m.hover_thrust_n - spec.thrust_min_n) / (spec.thrust_max_n - spec.thrust_min_n) - 1;
}

// x = alpha sqrt(a + 1) - beta is what the three parameters amount to. The objective: the worst thrust
// error over the action range. (Weighting the hover point more was tried: on the x500, holding hover
// within 0.65 N costs 3.1 N at full thrust; the module's fixed 0.8 x^2 + 0.2 x does not fit a motor
// whose rotor speed follows the command, so there is no setting that is right at both.)
double objective(const PolicySpec& spec, const Px4Motor& m, double alpha, double beta) {
  double worst = 0;
  for (int i = 0; i < kFitPoints; ++i)
    worst = std::max(worst, std::fabs(thrust_error(spec, m, alpha, beta, -1 + 2.0 * i / (kFitPoints - 1))));
  return worst;
}

}  // namespace

double px4_motor_command(double action, double thrust_coef, double min_rpm, double max_rpm) {
  const double k = thrust_coef / 1e5;
  const double rpm = 60 * std::sqrt((std::clamp(action, -1.0, 1.0) + 1) / k);
  const double x = std::clamp((rpm - min_rpm) / (max_rpm - min_rpm), 0.0, 1.0);
  return 0.8 * x * x + 0.2 * x;
}

double motor_thrust(const Px4Motor& m, double c) {
  return m.max_thrust_n * core::command_to_thrust_fraction(c, m.thrust_curve);
}

Px4ActionMapping fit_px4_action_mapping(const PolicySpec& spec, const Px4Motor& m) {
  if (spec.thrust_min_n != 0)
    throw std::invalid_argument(
        "mc_nn_control maps an action a to a thrust proportional to a + 1; the policy's "
        "thrust_min " +
        std::to_string(spec.thrust_min_n) + " N has no place in it");
  if (!(m.max_thrust_n > 0) || !(m.max_rpm > 0) || !(m.thrust_curve >= 0 && m.thrust_curve <= 1))
    throw std::invalid_argument(
        "robot motor model: max_thrust, max_rotor_speed > 0 and thrust_curve_factor in [0, 1] needed");
  // A grid first (the objective has several valleys), then a shrinking pattern search from its best.
  double best_alpha = 0, best_beta = 0, best = 1e300;
  for (int i = 1; i <= 120; ++i)
    for (int j = 0; j < 50; ++j) {
      const double alpha = 0.0125 * i, beta = 0.02 * j;
      const double e = objective(spec, m, alpha, beta);
      if (e < best) best = e, best_alpha = alpha, best_beta = beta;
    }
  for (double span = 0.05; span > 1e-7; span *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int da = -1; da <= 1; ++da)
        for (int db = -1; db <= 1; ++db) {
          const double alpha = best_alpha * (1 + da * span), beta = best_beta + db * span;
          if (alpha <= 0 || beta < 0 || beta >= 0.99) continue;  // MC_NN_MIN_RPM >= 0
          const double e = objective(spec, m, alpha, beta);
          if (e < best - 1e-12) {
            best = e, best_alpha = alpha, best_beta = beta;
            improved = true;
          }
        }
    }
  }
  // Back to the module's parameters: alpha = 60 / (sqrt(k) (max - min)) and beta = min / (max - min). One of
  // the three is free: take the motor's own max rpm, unless that puts MC_NN_THRST_COEF outside the range
  // its metadata allows (0.01 to 5); then the coefficient is clamped and the rpm limits follow (the
  // commands are the same, the rpm values are then only a scale).
  Px4ActionMapping p;
  auto set_from_span = [&](double span_rpm) {
    p.min_rpm = static_cast<int32_t>(std::lround(best_beta * span_rpm));
    p.max_rpm = static_cast<int32_t>(std::lround(best_beta * span_rpm + span_rpm));
    const double sqrt_k = 60 / (best_alpha * (p.max_rpm - p.min_rpm));
    p.thrust_coef = sqrt_k * sqrt_k * 1e5;
  };
  set_from_span(m.max_rpm / (1 + best_beta));
  if (p.thrust_coef < kPx4ThrustCoefMin || p.thrust_coef > kPx4ThrustCoefMax) {
    const double coef = std::clamp(p.thrust_coef, kPx4ThrustCoefMin, kPx4ThrustCoefMax);
    set_from_span(60 / (best_alpha * std::sqrt(coef / 1e5)));
  }
  if (p.max_rpm > kPx4RpmMax)
    throw std::invalid_argument("the fitted MC_NN_MAX_RPM " + std::to_string(p.max_rpm) + " exceeds the module's " +
                                std::to_string(kPx4RpmMax));
  // The error as the module computes it, with the rounded integers.
  for (int i = 0; i < kFitPoints; ++i) {
    const double a = -1 + 2.0 * i / (kFitPoints - 1);
    const double e =
        std::fabs(motor_thrust(m, px4_motor_command(a, p.thrust_coef, p.min_rpm, p.max_rpm)) - nnfc_thrust(spec, a));
    if (e > p.worst_error_n) p.worst_error_n = e, p.worst_at_action = a;
  }
  const double ah = hover_action(spec, m);
  p.hover_error_n = motor_thrust(m, px4_motor_command(ah, p.thrust_coef, p.min_rpm, p.max_rpm)) - nnfc_thrust(spec, ah);
  return p;
}

std::vector<std::string> px4_incompatibilities(std::span<const uint8_t> model) {
  const GraphSummary g = summarize_graph(model);
  std::vector<std::string> why;
  for (size_t i = 0; i < g.ops.size(); ++i) {
    if (std::find(std::begin(kPx4Ops), std::end(kPx4Ops), g.ops[i]) != std::end(kPx4Ops)) continue;
    why.push_back("operator " + std::to_string(i) + " is " + nn::builtin_op_name(g.ops[i]) +
                  ", which mc_nn_control's op resolver does not register (it has FULLY_CONNECTED, RELU, ADD)");
  }
  if (g.inputs != 1 || g.outputs != 1) why.push_back("the module runs one input and one output tensor");
  if (g.input_type != 0 || g.output_type != 0) why.push_back("the module reads and writes float32 tensors");
  if (g.input_shape != std::vector<int32_t>{1, 15}) why.push_back("the module fills a [1,15] input");
  if (g.output_shape != std::vector<int32_t>{1, 4}) why.push_back("the module reads a [1,4] output");
  return why;
}

void write_px4_export(const std::string& dir, std::span<const uint8_t> model, const Px4ActionMapping& p,
                      const std::string& description) {
  const auto why = px4_incompatibilities(model);
  if (!why.empty()) {
    std::string msg = "mc_nn_control cannot run this model:";
    for (const auto& w : why) msg += "\n  " + w;
    throw std::invalid_argument(msg);
  }
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const fs::path d(dir);
  // The module's own header declares the size as a constexpr: both files are replaced together.
  write_file((d / kPx4ModelHeader).string(),
             std::string("// ") + description + " (written by nnfc export --px4)\n#include <cstdint>\n\n" +
                 "constexpr unsigned int control_net_tflite_size = " + std::to_string(model.size()) + ";\n" +
                 "extern const unsigned char control_net_tflite[];\n");
  write_file((d / kPx4ModelSource).string(),
             std::string("// ") + description + " (written by nnfc export --px4)\n#include \"" + kPx4ModelHeader +
                 "\"\n\nalignas(16) const unsigned char control_net_tflite[] = {\n" + xxd_array_body(model) + "};\n");
  char params[512];
  std::snprintf(params, sizeof params,
                "# mc_nn_control action mapping for %s (nnfc export --px4)\n"
                "# Reproduces nnfc's newton mapping within %.3f N per motor (worst at action %.2f), %+.3f N at hover.\n"
                "# Vehicle-Id\tComponent-Id\tName\tValue\tType\n"
                "1\t1\tMC_NN_THRST_COEF\t%.6f\t9\n"
                "1\t1\tMC_NN_MIN_RPM\t%d\t6\n"
                "1\t1\tMC_NN_MAX_RPM\t%d\t6\n",
                description.c_str(), p.worst_error_n, p.worst_at_action, p.hover_error_n, p.thrust_coef, p.min_rpm,
                p.max_rpm);
  write_file((d / "nnfc_policy.params").string(), std::string(params));
  write_file(
      (d / "README.md").string(),
      "# " + description +
          " for PX4's mc_nn_control\n\n"
          "1. Copy control_net.cpp and control_net.hpp over the module's files in\n"
          "   src/modules/mc_nn_control/ and build PX4 as usual.\n"
          "2. Load nnfc_policy.params (QGroundControl: Vehicle Setup > Parameters > Tools > Load from file),\n"
          "   or `param set` the three values it holds.\n\n"
          "The model uses only FULLY_CONNECTED, RELU and ADD (what the module's op resolver registers), float32\n"
          "[1,15] -> [1,4]. The module does not rotate the observation into the setpoint's heading as nnfc's\n"
          "neural mode does: the policy holds the yaw it was trained around.\n\n"
          "Thrust: the module turns an action into an rpm fraction x and commands 0.8 x^2 + 0.2 x. On this\n"
          "vehicle's motor model that reproduces nnfc's newtons within " +
          std::to_string(p.worst_error_n).substr(0, 5) + " N per motor at worst and " +
          std::to_string(p.hover_error_n).substr(0, 6) +
          " N at hover; the policy's feedback has to absorb the rest.\n");
}

}  // namespace nnfc::exporter
