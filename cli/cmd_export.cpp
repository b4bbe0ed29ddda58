// `nnfc export WEIGHTS --out model.tflite [--int8 --calibration FILE] [--c-array model.c] [--px4 DIR --robot R]`
// WEIGHTS: an nnfc weights file (YAML, export/weights_file.h), a training checkpoint (learn/), or a
// float32 .tflite whose dense network is read back (e.g. to quantize a policy converted elsewhere).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "json_out.h"
#include "export/c_array.h"
#include "export/from_learn.h"
#include "export/px4_export.h"
#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "export/weights_file.h"
#include "learn/checkpoint.h"
#include "learn/evaluate.h"
#include "learn/position_task.h"
#include "sim/robot_config.h"
#include "tflite_policy.h"

namespace nnfc::cli {
namespace {

using namespace nnfc::exporter;

struct ExportArgs {
  std::string weights, out, calibration, c_array, name, policy_spec, description = "nnfc export";
  bool int8 = false, int8_io = false, per_tensor = false;
  std::string int8_scheme = "hybrid";
  double activation_quantile = -1;  // < 0: the scheme's
  std::string robot, task;          // with --int8: the deployed eval of the float and the int8 model, side by side
  std::string px4;                  // PX4 mc_nn_control drop-in (C array + action-mapping parameters) for --robot
};

void print_eval(const char* label, const learn::EvalResult& r) {
  const bool alive = r.crashes<r.starts, reached = r.successes> 0;
  const double NA = std::nan("");
  std::printf(
      "  %-6s success %5.1f%%, crashes %d, envelope trips %d, hover error %s m, time to reach %s s, hold std %s, mean "
      "|du| %s\n",
      label, 100 * r.success_rate, r.crashes, r.envelope_trips, text_num(alive ? r.hover_error_mean : NA, 4).c_str(),
      text_num(reached ? r.time_to_reach_mean : NA, 3).c_str(), text_num(r.actuation.hold_std, 4).c_str(),
      text_num(r.actuation.mean_abs_change, 4).c_str());
}

Network load_network(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file(path);
  if (bytes.size() >= 8 && std::equal(bytes.begin() + 4, bytes.begin() + 8, "TFL3"))
    return network_from_tflite(bytes, path);
  if (bytes.size() >= 8 && std::equal(bytes.begin(), bytes.begin() + 8, "NNFCPPO1"))
    return from_dense_net(learn::load_policy(path));
  return parse_weights(std::string(bytes.begin(), bytes.end()), path);
}

// One sample per line, comma-separated; blank lines and lines starting with '#' are skipped.
std::vector<std::vector<float>> load_calibration(const std::string& path, int size) {
  const std::vector<uint8_t> bytes = read_file(path);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::vector<std::vector<float>> rows;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<float> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const float v = std::strtof(cell.c_str(), &end);
      if (end == cell.c_str() || std::string(end).find_first_not_of(" \t\r") != std::string::npos || !std::isfinite(v))
        throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": '" + cell + "' is not a finite number");
      row.push_back(v);
    }
    if (row.size() != static_cast<size_t>(size))
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": " + std::to_string(row.size()) +
                                  " values, the network takes " + std::to_string(size));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw std::invalid_argument(path + ": no calibration samples");
  return rows;
}

std::string layer_sizes(const Network& net) {
  std::string s = std::to_string(net.input_size());
  for (const DenseLayer& d : net.layers)
    s += std::string(" -> ") + std::to_string(d.out) + " " + activation_name(d.act);
  return s;
}

// An output file's folder must exist and the file must not be a folder: checked before anything is written.
void check_output_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  if (fs::is_directory(path)) throw std::invalid_argument(option + " " + path + ": is a folder, not a file");
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw std::invalid_argument(option + " " + path + ": no folder " + dir.string());
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

int run_export(const ExportArgs& a) {
  // Everything is read and checked first; only then is anything written.
  Network net = load_network(a.weights);
  if (!a.policy_spec.empty()) {
    if (a.policy_spec == "x500")
      net.policy = x500_policy_spec();
    else {
      const auto text = read_file(a.policy_spec);
      net.policy = parse_policy_spec(std::string(text.begin(), text.end()), a.policy_spec);
    }
  }
  validate(net);
  std::optional<sim::RobotConfig> robot;
  std::optional<learn::TaskConfig> task;
  if (!a.robot.empty()) robot = sim::load_robot_config(a.robot);
  if (!a.task.empty()) task = learn::load_task_config(a.task);
  if (!a.px4.empty()) {
    if (!net.policy)
      throw std::invalid_argument(a.weights + ": no policy spec (its thrust mapping); give --policy-spec");
    if (std::filesystem::exists(a.px4) && !std::filesystem::is_directory(a.px4))
      throw std::invalid_argument("--px4 " + a.px4 + ": not a folder");
  }
  check_output_file("--out", a.out);
  check_output_file("--c-array", a.c_array);
  if (!a.name.empty() && !is_c_identifier(a.name))
    throw std::invalid_argument("--name '" + a.name + "': not a C identifier");
  if (!a.out.empty() && !a.c_array.empty() && std::filesystem::absolute(a.out) == std::filesystem::absolute(a.c_array))
    throw std::invalid_argument("--out and --c-array name the same file " + a.out);
  WriteOptions wo;
  wo.description = a.description;
  wo.int8_io = a.int8_io;
  std::vector<uint8_t> model;
  std::printf("network: %s%s\n", layer_sizes(net).c_str(), net.policy ? " (with policy spec)" : "");
  if (a.int8) {
    const auto calib = load_calibration(a.calibration, net.input_size());
    QuantizeOptions qo = a.int8_scheme == "tflite" ? QuantizeOptions{} : QuantizeOptions::flight_quality();
    if (a.int8_scheme == "per-input") {
      qo.float_layers = 0;
      qo.per_input_range = true;
    }
    qo.per_channel = !a.per_tensor;
    if (a.activation_quantile > 0) qo.activation_range_quantile = a.activation_quantile;
    const QuantizedNetwork q = quantize(net, calib, qo);
    model = write_tflite(q, wo);
    double worst = 0;
    for (const auto& x : calib) {
      const auto yf = evaluate(net, x);
      const auto yq = evaluate_quantized(q, x);
      for (size_t i = 0; i < yf.size(); ++i) {
        // What flies: the consumer clamps each action to the spec's range.
        double f = yf[i], g = yq[i];
        if (net.policy && net.policy->action.size() == yf.size()) {
          f = std::clamp(f, net.policy->action[i].min, net.policy->action[i].max);
          g = std::clamp(g, net.policy->action[i].min, net.policy->action[i].max);
        }
        worst = std::max(worst, std::fabs(f - g));
      }
    }
    std::printf(
        "int8 (%s: %zu float layer(s), %s input range, activation ranges from the %g quantile, %s weights, "
        "%s I/O): worst |int8 - float| on the %zu calibration samples: %.6g\n",
        a.int8_scheme.c_str(), q.float_layers.size(), q.input_prescale.empty() ? "one" : "per-input",
        qo.activation_range_quantile, a.per_tensor ? "per-tensor" : "per-channel", a.int8_io ? "int8" : "float",
        calib.size(), worst);
  } else {
    model = write_tflite(net, wo);
  }
  if (!a.px4.empty()) {  // everything checked before anything is written
    const sim::MotorConfig& mc = robot->motors.front();
    const Px4Motor motor{mc.max_thrust, mc.max_rotor_speed * 60 / (2 * M_PI), mc.thrust_curve_factor,
                         robot->mass * 9.80665 / static_cast<double>(robot->motors.size())};
    const Px4ActionMapping p = fit_px4_action_mapping(*net.policy, motor);
    write_px4_export(a.px4, model, p,
                     robot->name + " policy from " + std::filesystem::path(a.weights).filename().string(),
                     mc.thrust_curve_factor, &*net.policy);
    std::printf(
        "wrote %s/{control_net.cpp,control_net.hpp,nnfc_policy.params,README.md}: MC_NN_THRST_COEF %.4f, "
        "MC_NN_MIN_RPM %d, MC_NN_MAX_RPM %d, THR_MDL_FAC %.4f; thrust within %.3f N of nnfc's mapping (%.1f%% of "
        "the %.1f N range), %+.4f N at hover\n",
        a.px4.c_str(), p.thrust_coef, p.min_rpm, p.max_rpm, p.thr_mdl_fac, p.worst_error_n,
        100 * p.worst_error_n / (net.policy->thrust_max_n - net.policy->thrust_min_n),
        net.policy->thrust_max_n - net.policy->thrust_min_n, p.hover_error_n);
  }
  if (!a.out.empty()) {
    write_file(a.out, model);
    std::printf("wrote %s (%zu bytes)\n", a.out.c_str(), model.size());
  }
  if (a.int8 && robot && task) {
    const learn::EvalOptions eo = learn::eval_options(*task);
    const learn::BatchPolicy float_policy = [&net](const float* obs, int n, float* act) {
      for (int i = 0; i < n; ++i) {
        const std::vector<float> x(obs + static_cast<size_t>(i) * learn::kObsSize,
                                   obs + static_cast<size_t>(i + 1) * learn::kObsSize);
        const auto y = evaluate(net, x);
        for (int j = 0; j < learn::kActSize; ++j)
          act[static_cast<size_t>(i) * learn::kActSize + j] = std::clamp(static_cast<float>(y[j]), -1.f, 1.f);
      }
    };
    std::printf("deployed eval (%s, %s, %d starts):\n", robot->name.c_str(), a.task.c_str(), eo.starts);
    print_eval("float", learn::evaluate_position(*robot, *task, float_policy, eo));
    print_eval("int8", learn::evaluate_position(*robot, *task, tflite_batch_policy(a.out), eo));
  }
  if (!a.c_array.empty()) {
    const std::filesystem::path c(a.c_array);
    const std::filesystem::path h = std::filesystem::path(c).replace_extension(".h");
    const std::string stem = a.out.empty() ? c.filename().replace_extension(".tflite").string()
                                           : std::filesystem::path(a.out).filename().string();
    const std::string name = a.name.empty() ? c_identifier(stem) : a.name;
    const CArray arr = to_c_array(model, name, h.filename().string());
    write_file(c.string(), arr.source);
    write_file(h.string(), arr.header);
    std::printf("wrote %s and %s (symbol %s, %s_len)\n", c.string().c_str(), h.string().c_str(), name.c_str(),
                name.c_str());
  }
  return 0;
}

RegisterCommand reg{
    "export", "Convert a weights file / checkpoint / float .tflite to .tflite (float32 or int8) and a C array",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<ExportArgs>();
      sub.add_option("weights", a->weights, "nnfc weights file (YAML), training checkpoint, or float32 .tflite")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("--out,-o", a->out, "output .tflite");
      auto* int8 = sub.add_flag("--int8", a->int8, "post-training int8 quantization (needs --calibration)");
      sub.add_option("--calibration", a->calibration,
                     "representative inputs: one sample per line, comma-separated (# comments)")
          ->check(CLI::ExistingFile);
      sub.add_flag("--int8-io", a->int8_io, "int8 graph input/output (default: float in, float out)")->needs(int8);
      sub.add_flag("--per-tensor", a->per_tensor, "one weight scale per layer instead of per output channel")
          ->needs(int8);
      sub.add_option("--int8-scheme", a->int8_scheme,
                     "hybrid (default): first layer float32, the rest int8; per-input: every layer int8, each input "
                     "quantized over its own range (a float MUL before QUANTIZE); tflite: TFLite converter's scheme "
                     "(one input range, min/max ranges)")
          ->check(CLI::IsMember({"hybrid", "per-input", "tflite"}))
          ->needs(int8);
      sub.add_option("--activation-quantile", a->activation_quantile,
                     "ranges of the int8 activations from the (1-q, q) quantiles of the calibration values "
                     "(hybrid, per-input: 0.999; 1 = min/max)")
          ->check(CLI::Range(0.5, 1.0))
          ->needs(int8);
      sub.add_option("--robot", a->robot,
                     "with --int8: evaluate the float and the int8 model on this robot (needs --task); with --px4: "
                     "the vehicle whose motors the action-mapping parameters are fitted to");
      sub.add_option("--task", a->task, "task config of that evaluation")->needs(int8);
      sub.add_option("--c-array", a->c_array, "also write the model as C source (and a .h beside it)");
      sub.add_option("--px4", a->px4,
                     "write PX4 mc_nn_control's control_net.cpp/.hpp and a parameter file reproducing nnfc's thrust "
                     "mapping on --robot into this folder (float models: the module registers FULLY_CONNECTED, "
                     "RELU, ADD)")
          ->excludes(int8);
      sub.add_option("--name", a->name, "C array symbol (default: from the --out file name, as xxd -i)");
      sub.add_option("--policy-spec", a->policy_spec,
                     "policy spec to embed: 'x500' or a JSON file (overrides the weights file's); not a .tflite: "
                     "--policy is one elsewhere");
      sub.add_option("--description", a->description, "Model.description");
      // --policy is a .tflite everywhere else: here it was the spec; say so rather than "not expected".
      auto old_policy = std::make_shared<std::string>();
      CLI::Option* old = sub.add_option("--policy", *old_policy)->group("");
      return [a, old, old_policy]() {
        if (old->count())
          throw std::invalid_argument(
              "--policy: export embeds a policy spec with --policy-spec ('x500' or a JSON file)");
        if (a->out.empty() && a->px4.empty()) throw std::invalid_argument("--out (or --px4 DIR) is required");
        if (!a->px4.empty() && a->robot.empty())
          throw std::invalid_argument("--px4 needs --robot (the vehicle's motors)");
        if (a->int8 && a->robot.empty() != a->task.empty())
          throw std::invalid_argument("--robot and --task go together");
        if (!a->int8 && !a->task.empty()) throw std::invalid_argument("--task is only used with --int8");
        if (!a->int8 && a->px4.empty() && !a->robot.empty())
          throw std::invalid_argument("--robot is only used with --int8 (with --task) or --px4");
        if (a->int8 && a->calibration.empty()) throw std::invalid_argument("--int8 needs --calibration FILE");
        if (!a->int8 && !a->calibration.empty()) throw std::invalid_argument("--calibration is only used with --int8");
        if (a->int8_io && a->int8_scheme != "tflite")
          throw std::invalid_argument(
              "--int8-io needs --int8-scheme tflite (an int8 graph input has one range and no "
              "float first layer)");
        return run_export(*a);
      };
    }};

}  // namespace
}  // namespace nnfc::cli
