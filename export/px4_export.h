// What PX4's mc_nn_control module needs to fly an nnfc policy (`nnfc export --px4 DIR`).
//
// Facts about that module (PX4-Autopilot src/modules/mc_nn_control, read for this, not copied):
//  - it compiles the model from control_net.cpp, symbol `control_net_tflite` (const unsigned char[]), with
//    its size as `control_net_tflite_size` in control_net.hpp;
//  - its TFLite Micro op resolver registers FULLY_CONNECTED, RELU and ADD only, float32 in and out;
//  - it maps each action a in [-1, 1] to a motor command through three parameters (actions_rescale.hpp,
//    older versions inline in mc_nn_control.cpp: the same formula without the clamp):
//      rpm = 60 sqrt((a + 1) / k),  k = MC_NN_THRST_COEF / 1e5,
//      x = clamp((rpm - MC_NN_MIN_RPM) / (MC_NN_MAX_RPM - MC_NN_MIN_RPM), 0, 1),
//      u = 0.8 x^2 + 0.2 x,
//    and publishes u on actuator_motors;
//  - PX4's output module (mixer_module FunctionMotors) reads actuator_motors as a thrust fraction and inverts
//    the THR_MDL_FAC curve on it: the motor gets the command c with F c^2 + (1 - F) c = u (F = THR_MDL_FAC,
//    no inversion for F = 0).
// nnfc's mapping is in newtons (CONVENTIONS.md): T = (a + 1) / 2 (t_max - t_min) + t_min per motor, and
// the vehicle turns a command c into thrust max_thrust (f c^2 + (1 - f) c) (its thrust curve f). So PX4's
// thrust is max_thrust G_f(G_F^-1(0.8 x^2 + 0.2 x)) with x = alpha sqrt(a + 1) - beta. It is nnfc's
// exactly where F = 0.8, f = 1, beta = 0 (a motor whose thrust goes with the square of the command);
// otherwise the export fits alpha, beta and F (least squares over the action range, hover held exact)
// and reports the residual. F is also what PX4's own controllers' outputs go through.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "export/policy_spec.h"
#include "nn/types.h"

namespace nnfc::exporter {

inline constexpr const char* kPx4ModelSymbol = "control_net_tflite";
inline constexpr const char* kPx4ModelSource = "control_net.cpp";
inline constexpr const char* kPx4ModelHeader = "control_net.hpp";
// The builtin operators mc_nn_control's op resolver registers (TFLite BuiltinOperator codes).
inline constexpr int32_t kPx4Ops[] = {int32_t(nn::BuiltinOp::kFullyConnected), int32_t(nn::BuiltinOp::kRelu),
                                      int32_t(nn::BuiltinOp::kAdd)};

// Parameter ranges in the module's metadata.
inline constexpr double kPx4ThrustCoefMin = 0.01, kPx4ThrustCoefMax = 5.0, kPx4ThrustCoefDefault = 1.2;
inline constexpr int32_t kPx4RpmMax = 80000;

struct Px4Motor {         // the vehicle's motors, from its robot config
  double max_thrust_n;    // per motor at command 1
  double max_rpm;         // at command 1
  double thrust_curve;    // THR_MDL_FAC
  double hover_thrust_n;  // per motor (mass g / motors): where the fit is held tightest
};

struct Px4ActionMapping {
  double thrust_coef = 0;    // MC_NN_THRST_COEF (k x 1e5)
  int32_t min_rpm = 0;       // MC_NN_MIN_RPM
  int32_t max_rpm = 0;       // MC_NN_MAX_RPM
  double thr_mdl_fac = 0;    // THR_MDL_FAC
  double worst_error_n = 0;  // worst |thrust(PX4 mapping) - thrust(nnfc mapping)| over a in [-1, 1], per motor
  double worst_at_action = 0;
  double rms_error_n = 0;              // over the same actions
  double hover_error_n = 0;            // signed, at the hover thrust
  double own_curve_worst_error_n = 0;  // the best worst error with THR_MDL_FAC at the motor's own curve
};

// The module's command u for action a (its formula above).
double px4_motor_command(double action, double thrust_coef, double min_rpm, double max_rpm);
// PX4's output module: the motor command for thrust fraction u under THR_MDL_FAC.
double px4_output_command(double u, double thr_mdl_fac);
// Thrust of the vehicle's motor at command c.
double motor_thrust(const Px4Motor& m, double command);
// Thrust of the vehicle's motor for action a under the exported parameters (the whole chain).
double px4_thrust(const Px4Motor& m, const Px4ActionMapping& p, double action);

// Fits the four parameters to the policy's newton mapping on this vehicle. Throws std::invalid_argument
// for a mapping the module cannot express (t_min > 0 is a thrust floor its a + 1 law has no term for).
Px4ActionMapping fit_px4_action_mapping(const PolicySpec& spec, const Px4Motor& motor);

// Why the module could not run this model: each operator it does not register, non-float32 input or
// output, shapes other than [1,15] -> [1,4]. Empty: it can.
std::vector<std::string> px4_incompatibilities(std::span<const uint8_t> model);

// Writes control_net.cpp / control_net.hpp, nnfc_policy.params (QGroundControl's parameter file format)
// and README.md into dir (motor_thrust_curve: the vehicle's own THR_MDL_FAC, for the README's comparison;
// spec, where given: the policy's, whose lean or tilt into the external force the README says PX4 lacks).
// Throws on incompatibilities, naming them.
void write_px4_export(const std::string& dir, std::span<const uint8_t> model, const Px4ActionMapping& mapping,
                      const std::string& description, double motor_thrust_curve, const PolicySpec* spec = nullptr);

}  // namespace nnfc::exporter
