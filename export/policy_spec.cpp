#include "export/policy_spec.h"

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace nnfc::exporter {

namespace {

using Json = nlohmann::ordered_json;  // keys in the order of the spec (policy_spec.h)

double finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("policy spec: ") + what + " is not finite");
  return v;
}

Json channels_json(const std::vector<Channel>& cs, const char* what) {
  Json a = Json::array();
  for (const Channel& c : cs)
    a.push_back({{"name", c.name}, {"min", finite(c.min, what)}, {"max", finite(c.max, what)}});
  return a;
}

double get_number(const YAML::Node& n, const char* key, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v) throw std::invalid_argument(where + ": missing key '" + key + "'");
  double d;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(where + "." + key + ": not a number");
  }
  if (!std::isfinite(d)) throw std::invalid_argument(where + "." + key + ": not finite");
  return d;
}

std::vector<Channel> get_channels(const YAML::Node& n, const char* key, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v) throw std::invalid_argument(where + ": missing key '" + key + "'");
  if (!v.IsSequence()) throw std::invalid_argument(where + "." + key + ": expected a list of {name, min, max}");
  std::vector<Channel> out;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string w = where + "." + key + "[" + std::to_string(i) + "]";
    const YAML::Node c = v[i];
    if (!c.IsMap()) throw std::invalid_argument(w + ": expected {name, min, max}");
    if (!c["name"] || !c["name"].IsScalar()) throw std::invalid_argument(w + ": missing key 'name'");
    Channel ch{c["name"].as<std::string>(), get_number(c, "min", w), get_number(c, "max", w)};
    if (ch.min > ch.max) throw std::invalid_argument(w + ": min > max");
    out.push_back(std::move(ch));
  }
  return out;
}

}  // namespace

// nlohmann's number output is the shortest text that reads back to the same double, so the spec round-trips.
std::string to_json(const PolicySpec& spec) {
  Json j = {{"nnfc_policy", kPolicySpecVersion},
            {"rate_hz", finite(spec.rate_hz, "rate_hz")},
            {"frames", spec.frames},
            {"observation", channels_json(spec.observation, "an observation range")},
            {"action", channels_json(spec.action, "an action range")},
            {"thrust",
             {{"t_min_n", finite(spec.thrust_min_n, "thrust.t_min_n")},
              {"t_max_n", finite(spec.thrust_max_n, "thrust.t_max_n")}}}};
  if (spec.extf_k > 0) j["extf_k"] = finite(spec.extf_k, "extf_k");
  if (spec.extf_tilt > 0) j["extf_tilt"] = finite(spec.extf_tilt, "extf_tilt");
  return j.dump();
}

PolicySpec policy_spec_from_yaml(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) throw std::invalid_argument(where + ": expected a mapping with the policy spec");
  if (n["nnfc_policy"]) {
    const double v = get_number(n, "nnfc_policy", where);
    if (v != kPolicySpecVersion)
      throw std::invalid_argument(where + ".nnfc_policy: version " + n["nnfc_policy"].Scalar() +
                                  " is not supported (expected " + std::to_string(kPolicySpecVersion) + ")");
  }
  PolicySpec s;
  s.rate_hz = get_number(n, "rate_hz", where);
  if (!(s.rate_hz > 0)) throw std::invalid_argument(where + ".rate_hz: must be positive");
  if (n["frames"]) s.frames = n["frames"].as<std::string>();
  s.observation = get_channels(n, "observation", where);
  s.action = get_channels(n, "action", where);
  const YAML::Node t = n["thrust"];
  if (!t || !t.IsMap()) throw std::invalid_argument(where + ": missing key 'thrust' ({t_min_n, t_max_n})");
  s.thrust_min_n = get_number(t, "t_min_n", where + ".thrust");
  s.thrust_max_n = get_number(t, "t_max_n", where + ".thrust");
  if (s.thrust_min_n > s.thrust_max_n) throw std::invalid_argument(where + ".thrust: t_min_n > t_max_n");
  if (n["extf_k"]) {
    s.extf_k = get_number(n, "extf_k", where);
    if (!(s.extf_k >= 0)) throw std::invalid_argument(where + ".extf_k: must be >= 0");
  }
  if (n["extf_tilt"]) {
    s.extf_tilt = get_number(n, "extf_tilt", where);
    if (!(s.extf_tilt >= 0)) throw std::invalid_argument(where + ".extf_tilt: must be >= 0");
  }
  return s;
}

PolicySpec parse_policy_spec(std::string_view json, const std::string& where) {
  YAML::Node n;
  try {
    n = YAML::Load(std::string(json));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + ": not valid JSON: " + e.what());
  }
  return policy_spec_from_yaml(n, where);
}

PolicySpec x500_policy_spec() {
  PolicySpec s;
  s.rate_hz = 100;
  s.frames =
      "observation: position error (setpoint - position) world ENU [m], first two rows of R body FLU -> world ENU, "
      "linear velocity world ENU [m/s], angular velocity body FLU [rad/s]; action: PX4 quad-X motor order";
  const char* axes[] = {"x", "y", "z"};
  for (const char* a : axes) s.observation.push_back({std::string("pos_err_enu_") + a, -2, 2});
  for (const char* r : {"r00", "r01", "r02", "r10", "r11", "r12"})
    s.observation.push_back({std::string("rot6d_") + r, -1, 1});
  for (const char* a : axes) s.observation.push_back({std::string("vel_enu_") + a, -3, 3});
  for (const char* a : axes) s.observation.push_back({std::string("rate_flu_") + a, -3, 3});
  for (const char* m : {"motor1_front_right", "motor2_rear_left", "motor3_front_left", "motor4_rear_right"})
    s.action.push_back({m, -1, 1});
  s.thrust_min_n = 0;
  s.thrust_max_n = 8;
  return s;
}

}  // namespace nnfc::exporter
