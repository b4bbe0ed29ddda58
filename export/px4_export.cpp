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

double hover_action(const PolicySpec& spec, const Px4Motor& m) {
  return 2 * (m.hover_thrust_n - spec.thrust_min_n) / (spec.thrust_max_n - spec.thrust_min_n) - 1;
}

// The module's polynomial and its inverse on [0, 1].
double module_poly(double x) { return 0.8 * x * x + 0.2 * x; }
double module_poly_inverse(double u) { return (-0.2 + std::sqrt(0.04 + 3.2 * std::clamp(u, 0.0, 1.0))) / 1.6; }

// x = alpha sqrt(a + 1) - beta is what MC_NN_THRST_COEF and the rpm limits amount to; f is THR_MDL_FAC.
double chain_thrust(const Px4Motor& m, double alpha, double beta, double f, double a) {
  const double x = std::clamp(alpha * std::sqrt(std::clamp(a, -1.0, 1.0) + 1) - beta, 0.0, 1.0);
  return motor_thrust(m, px4_output_command(module_poly(x), f));
}

struct Shape {
  double alpha = 0, beta = 0, f = 0, sse = 1e300;
};

// A thrust mapping's error against nnfc's newtons over the fit's actions: the squared sum and the worst.
struct ThrustErrors {
  double sse = 0, worst = 0, worst_at = 0;
};
template <class Thrust>
ThrustErrors thrust_errors(const PolicySpec& spec, Thrust&& thrust) {
  ThrustErrors r;
  for (int i = 0; i < kFitPoints; ++i) {
    const double a = -1 + 2.0 * i / (kFitPoints - 1);
    const double e = thrust(a) - nnfc_thrust(spec, a);
    r.sse += e * e;
    if (std::fabs(e) > r.worst) r.worst = std::fabs(e), r.worst_at = a;
  }
  return r;
}

// For (beta, f): the alpha that makes hover exact (the fit's weight sits there), and the squared thrust
// error summed over the action range. Hover exact: thrust_fraction(hover) -> the output command c_h ->
// the module command u_h = f c_h^2 + (1 - f) c_h (what PX4's output inverts back to c_h) -> x_h.
Shape shape_at(const PolicySpec& spec, const Px4Motor& m, double beta, double f) {
  Shape sh;
  const double c_h = core::thrust_fraction_to_command(m.hover_thrust_n / m.max_thrust_n, m.thrust_curve);
  const double x_h = module_poly_inverse(core::command_to_thrust_fraction(c_h, f));
  const double s_h = std::sqrt(hover_action(spec, m) + 1);
  if (!(s_h > 0)) return sh;
  sh.alpha = (x_h + beta) / s_h, sh.beta = beta, sh.f = f;
  sh.sse = thrust_errors(spec, [&](double a) { return chain_thrust(m, sh.alpha, beta, f, a); }).sse;
  return sh;
}

// The least-squares shape: over beta and THR_MDL_FAC (fixed_f < 0), or over beta with THR_MDL_FAC fixed.
// A grid first, then a shrinking pattern search from its best.
Shape best_shape(const PolicySpec& spec, const Px4Motor& m, double fixed_f) {
  const bool free_f = fixed_f < 0;
  Shape best;
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j <= (free_f ? 20 : 0); ++j) {
      const Shape sh = shape_at(spec, m, 0.01 * i, free_f ? 0.05 * j : fixed_f);
      if (sh.sse < best.sse) best = sh;
    }
  for (double span = 0.02; span > 1e-9; span *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int db = -1; db <= 1; ++db)
        for (int df = free_f ? -1 : 0; df <= (free_f ? 1 : 0); ++df) {
          const double beta = best.beta + db * span, f = best.f + df * span;
          if (beta < 0 || beta >= 0.99 || f < 0 || f > 1) continue;  // MC_NN_MIN_RPM >= 0; THR_MDL_FAC in [0, 1]
          const Shape sh = shape_at(spec, m, beta, f);
          if (sh.sse < best.sse - 1e-15) {
            best = sh;
            improved = true;
          }
        }
    }
  }
  return best;
}

}  // namespace

double px4_motor_command(double action, double thrust_coef, double min_rpm, double max_rpm) {
  const double k = thrust_coef / 1e5;
  const double rpm = 60 * std::sqrt((std::clamp(action, -1.0, 1.0) + 1) / k);
  const double x = std::clamp((rpm - min_rpm) / (max_rpm - min_rpm), 0.0, 1.0);
  return module_poly(x);
}

double px4_output_command(double u, double thr_mdl_fac) {
  if (!(thr_mdl_fac > 1.1920929e-07)) return u;  // PX4 skips the inversion for a factor of (about) 0
  return core::thrust_fraction_to_command(u, thr_mdl_fac);
}

double motor_thrust(const Px4Motor& m, double c) {
  return m.max_thrust_n * core::command_to_thrust_fraction(c, m.thrust_curve);
}

double px4_thrust(const Px4Motor& m, const Px4ActionMapping& p, double action) {
  return motor_thrust(
      m, px4_output_command(px4_motor_command(action, p.thrust_coef, p.min_rpm, p.max_rpm), p.thr_mdl_fac));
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
  if (!(m.hover_thrust_n > 0 && m.hover_thrust_n < std::min(m.max_thrust_n, spec.thrust_max_n)))
    throw std::invalid_argument("the hover thrust per motor must lie inside the policy's and the motor's range");
  // Least squares over the action range with hover held exact, over beta (MC_NN_MIN_RPM's share of the
  // rpm span) and THR_MDL_FAC: a grid, then a shrinking pattern search from its best.
  const Shape best = best_shape(spec, m, -1);
  // Back to the module's parameters: alpha = 60 / (sqrt(k) (max - min)) and beta = min / (max - min). One of
  // the three is a free scale: take the motor's own max rpm when that puts MC_NN_THRST_COEF well inside the
  // range its metadata allows (0.01 to 5), else the module's default coefficient 1.2 (the rpm limits then
  // follow; only their ratio and the coefficient's product with them matter).
  Px4ActionMapping p;
  p.thr_mdl_fac = std::round(best.f * 1e4) / 1e4;
  auto set_from_span = [&](double span_rpm) {
    p.min_rpm = static_cast<int32_t>(std::lround(best.beta * span_rpm));
    p.max_rpm = static_cast<int32_t>(std::lround(best.beta * span_rpm + span_rpm));
    const double sqrt_k = 60 / (best.alpha * (p.max_rpm - p.min_rpm));
    p.thrust_coef = std::round(sqrt_k * sqrt_k * 1e11) / 1e6;  // as the parameter file writes it
  };
  set_from_span(m.max_rpm / (1 + best.beta));
  if (p.thrust_coef < 2 * kPx4ThrustCoefMin || p.thrust_coef > 0.9 * kPx4ThrustCoefMax)
    set_from_span(60 / (best.alpha * std::sqrt(kPx4ThrustCoefDefault / 1e5)));
  if (p.max_rpm > kPx4RpmMax)
    throw std::invalid_argument("the fitted MC_NN_MAX_RPM " + std::to_string(p.max_rpm) + " exceeds the module's " +
                                std::to_string(kPx4RpmMax));
  // The errors as PX4 computes the thrust, with the written (rounded) values.
  const ThrustErrors e = thrust_errors(spec, [&](double a) { return px4_thrust(m, p, a); });
  p.worst_error_n = e.worst, p.worst_at_action = e.worst_at;
  p.rms_error_n = std::sqrt(e.sse / kFitPoints);
  p.hover_error_n = px4_thrust(m, p, hover_action(spec, m)) - m.hover_thrust_n;
  // For comparison: THR_MDL_FAC left at the motor's own curve (what PX4's own controllers assume).
  const Shape own = best_shape(spec, m, m.thrust_curve);
  p.own_curve_worst_error_n =
      thrust_errors(spec, [&](double a) { return chain_thrust(m, own.alpha, own.beta, own.f, a); }).worst;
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
                      const std::string& description, double own_curve, const PolicySpec* spec) {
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
  char params[768];
  std::snprintf(params, sizeof params,
                "# mc_nn_control action mapping for %s (nnfc export --px4)\n"
                "# Reproduces nnfc's newton mapping within %.3f N per motor (worst at action %.2f, rms %.3f N), "
                "%+.3f N at hover.\n"
                "# THR_MDL_FAC: PX4's output module inverts it on the module's commands (and on its own\n"
                "# controllers'); the mapping holds with this value.\n"
                "# Vehicle-Id\tComponent-Id\tName\tValue\tType\n"
                "1\t1\tMC_NN_THRST_COEF\t%.6f\t9\n"
                "1\t1\tMC_NN_MIN_RPM\t%d\t6\n"
                "1\t1\tMC_NN_MAX_RPM\t%d\t6\n"
                "1\t1\tTHR_MDL_FAC\t%.4f\t9\n",
                description.c_str(), p.worst_error_n, p.worst_at_action, p.rms_error_n, p.hover_error_n, p.thrust_coef,
                p.min_rpm, p.max_rpm, p.thr_mdl_fac);
  write_file((d / "nnfc_policy.params").string(), std::string(params));
  char residual[1024];
  std::snprintf(residual, sizeof residual,
                "MC_NN_THRST_COEF %.6f, MC_NN_MIN_RPM %d, MC_NN_MAX_RPM %d and THR_MDL_FAC %.4f reproduce\n"
                "nnfc's newtons on this vehicle's motor model within %.4f N per motor at worst (action %.2f),\n"
                "%.4f N rms over the action range and %+.4f N at hover (hover held exact, the rest a least-squares\n"
                "fit). THR_MDL_FAC also shapes PX4's own controllers' outputs, whose thrust feedback absorbs a value\n"
                "other than the motor's own curve; left at that curve (%.4f), the best the three MC_NN_ parameters\n"
                "do is %.3f N at worst.\n",
                p.thrust_coef, p.min_rpm, p.max_rpm, p.thr_mdl_fac, p.worst_error_n, p.worst_at_action, p.rms_error_n,
                p.hover_error_n, own_curve, p.own_curve_worst_error_n);
  // What nnfc's neural module adds to the observation from the external force estimate, which PX4's lacks.
  std::string wind;
  if (spec && (spec->extf_k > 0 || spec->extf_tilt > 0)) {
    std::string declared;
    for (const auto& [name, v] : {std::pair{"extf_k", spec->extf_k}, std::pair{"extf_tilt", spec->extf_tilt}}) {
      if (!(v > 0)) continue;
      char b[48];
      std::snprintf(b, sizeof b, "%s%s %g", declared.empty() ? "" : ", ", name, v);
      declared += b;
    }
    wind = "\nThe policy was trained leaning into the estimated external force (nnfc_policy metadata: " + declared +
           "):\nnnfc's neural mode moves its setpoint or tilts its attitude by that estimate; mc_nn_control has no\n"
           "such input. It flies there as on nnfc with NN_EXTF_K and NN_EXTF_TILT 0: held the same in still air,\n"
           "blown further off in wind.\n";
  }
  write_file(
      (d / "README.md").string(),
      "# " + description +
          " for PX4's mc_nn_control\n\n"
          "1. Copy control_net.cpp and control_net.hpp over the module's files in\n"
          "   src/modules/mc_nn_control/ and build PX4 as usual.\n"
          "2. Load nnfc_policy.params (QGroundControl: Vehicle Setup > Parameters > Tools > Load from file),\n"
          "   or `param set` the four values it holds.\n\n"
          "The model uses only FULLY_CONNECTED, RELU and ADD (what the module's op resolver registers), float32\n"
          "[1,15] -> [1,4]. The module does not rotate the observation into the setpoint's heading as nnfc's\n"
          "neural mode does: the policy holds the yaw it was trained around.\n\n"
          "Thrust: the module turns an action a into an rpm fraction x = clamp((60 sqrt((a + 1) / k) - min) /\n"
          "(max - min), 0, 1) and publishes u = 0.8 x^2 + 0.2 x; PX4's output stage inverts THR_MDL_FAC on u\n"
          "before the motor.\n\n" +
          residual +
          (p.min_rpm > 0 ? "\nMC_NN_MIN_RPM is above 0: this needs a module that clamps x at 0 (actions_rescale.hpp); "
                           "older\nversions command below zero under it, which PX4's output treats as disarmed.\n"
                         : "") +
          wind);
}

}  // namespace nnfc::exporter
