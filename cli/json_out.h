// JSON output of the `nnfc` commands, through nlohmann::json (never printf): strings are escaped, and a
// figure that does not exist (NaN, infinite) is null, never 0.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/evaluate.h"
#include "metrics/actuation.h"
#include "modules/neural_control/neural_fault.h"

namespace nnfc::cli {

using Json = nlohmann::ordered_json;  // keys in the order the command writes them

// v rounded to `decimals` places (what the text output shows), or null when it is not finite.
inline Json json_num(double v, int decimals = -1) {
  if (!std::isfinite(v)) return nullptr;
  if (decimals < 0) return v;
  if (decimals == 0 && std::fabs(v) < 9e18)
    return static_cast<long long>(std::llround(v));  // printf's %.0f: an integer
  const double p = std::pow(10.0, decimals);
  const double r = std::round(v * p) / p;
  return std::isfinite(r) ? Json(r) : Json(v);
}

// "n/a" in text for a figure that does not exist; otherwise printf's %.<decimals>f.
inline std::string text_num(double v, int decimals = 4) {
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// One object per line on stdout.
inline void print_json(const Json& j) {
  std::printf("%s\n", j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str());
}

inline Json actuation_json(const metrics::ActuationQuality& q, int decimals = -1) {
  return Json{{"hold_std", json_num(q.hold_std, decimals)},
              {"hold_std_max", json_num(q.hold_std_max, decimals)},
              {"mean_abs_change", json_num(q.mean_abs_change, decimals)},
              {"smoothness", json_num(q.smoothness, decimals)},
              {"saturated_fraction", json_num(q.saturated_fraction, decimals)},
              {"max_abs_change", json_num(q.max_abs_change, decimals)},
              {"rate_hz", json_num(q.rate_hz, decimals)},
              {"samples", q.samples}};
}

// The envelope's faults over the starts, by reason (the module's fault text), in the order first seen:
// how many, and how many of them on the first control step (the start state itself outside the envelope).
struct EnvelopeTrips {
  std::string reason;
  int count = 0, at_entry = 0;
};
inline std::vector<EnvelopeTrips> envelope_trip_reasons(const learn::EvalResult& r) {
  std::vector<EnvelopeTrips> out;
  for (const auto& s : r.per_start) {
    if (!s.envelope_fault) continue;
    const std::string why = neural_control::fault_reason(static_cast<neural_control::Fault>(s.envelope_fault));
    auto it = std::find_if(out.begin(), out.end(), [&](const EnvelopeTrips& p) { return p.reason == why; });
    if (it == out.end()) it = out.insert(out.end(), EnvelopeTrips{why, 0, 0});
    ++it->count;
    it->at_entry += s.envelope_fault_step == 0;
  }
  return out;
}

// learn::EvalResult as `nnfc eval --json` and train's summary.json have it (the one JSON form of an eval).
// A mean over no starts (no start succeeded, all crashed) does not exist: null.
inline Json eval_json(const learn::EvalResult& r) {
  const bool any_alive = r.crashes<r.starts, any_success = r.successes> 0;
  return Json{{"starts", r.starts},
              {"successes", r.successes},
              {"success_rate", json_num(r.success_rate)},
              {"crashes", r.crashes},
              {"envelope_trips", r.envelope_trips},
              {"starts_redrawn", r.starts_redrawn},
              {"envelope_trip_reasons",
               [&] {
                 Json o = Json::array();
                 for (const auto& t : envelope_trip_reasons(r))
                   o.push_back({{"reason", t.reason}, {"starts", t.count}, {"at_entry", t.at_entry}});
                 return o;
               }()},
              {"hover_error_mean_m", any_alive ? json_num(r.hover_error_mean) : Json()},
              {"hover_error_max_m", any_alive ? json_num(r.hover_error_max) : Json()},
              {"time_to_reach_mean_s", any_success ? json_num(r.time_to_reach_mean) : Json()},
              {"time_to_reach_max_s", any_success ? json_num(r.time_to_reach_max) : Json()},
              {"control_rate_hz", json_num(r.control_rate_hz)},
              {"hold_std", json_num(r.actuation.hold_std)},
              {"hold_std_max", json_num(r.actuation.hold_std_max)},
              {"mean_abs_change", json_num(r.actuation.mean_abs_change)},
              {"smoothness", json_num(r.actuation.smoothness)},
              {"saturated_fraction", json_num(r.actuation.saturated_fraction)},
              {"max_abs_change", json_num(r.actuation.max_abs_change)}};
}

}  // namespace nnfc::cli
