// What a policy's inputs and outputs mean, stored as JSON in the .tflite's Model.metadata (entry name
// "nnfc_policy") so that a policy file describes itself:
//   {"nnfc_policy": 1, "rate_hz": 100, "frames": "...",
//    "observation": [{"name": "pos_err_enu_x", "min": -2, "max": 2}, ...],
//    "action": [{"name": "motor1_front_right", "min": -1, "max": 1}, ...],
//    "thrust": {"t_min_n": 0, "t_max_n": 8}}
// thrust: motor i thrust T_i = (a_i + 1) / 2 * (t_max_n - t_min_n) + t_min_n newtons (CONVENTIONS.md).
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Node;
}

namespace nnfc::exporter {

inline constexpr const char* kPolicyMetadataName = "nnfc_policy";
inline constexpr int kPolicySpecVersion = 1;

struct Channel {
  std::string name;
  double min = 0;
  double max = 0;
};

struct PolicySpec {
  double rate_hz = 0;  // how often the policy is evaluated
  std::string frames;  // free text: frames/conventions of the observation
  std::vector<Channel> observation;
  std::vector<Channel> action;
  double thrust_min_n = 0;  // action -1 -> T_min, +1 -> T_max (newtons per motor)
  double thrust_max_n = 0;
  // The stiffness the neural module leans the policy into the estimated external force with (NN_EXTF_K,
  // 1/s^2), as it was trained (task extf_k); 0: none (not written).
  double extf_k = 0;
  // The gain the module tilts the attitude the policy sees into that estimate with (NN_EXTF_TILT), as it was
  // trained (task extf_tilt); 0: none (not written).
  double extf_tilt = 0;

  bool operator==(const PolicySpec&) const = default;
};
inline bool operator==(const Channel& a, const Channel& b) {
  return a.name == b.name && a.min == b.min && a.max == b.max;
}

std::string to_json(const PolicySpec& spec);  // one line, numbers in shortest round-trip form

// Parses the JSON above; throws std::invalid_argument naming the key that is missing or wrong.
// `where` prefixes the messages (file name, "metadata nnfc_policy", ...).
PolicySpec parse_policy_spec(std::string_view json, const std::string& where);
PolicySpec policy_spec_from_yaml(const YAML::Node& node, const std::string& where);

// The Aerial Gym / PX4 X500 position-tracking policy (CONVENTIONS.md): 15 observations in ENU/FLU, 4
// motor actions in [-1, 1] mapped to 0..8 N, 100 Hz. Observation ranges: the envelope such policies
// are tested in (position error 2 m, velocity 3 m/s, rates 3 rad/s, rotation entries [-1, 1]).
PolicySpec x500_policy_spec();

}  // namespace nnfc::exporter
