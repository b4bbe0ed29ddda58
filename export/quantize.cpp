#include "export/quantize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace nnfc::exporter {

namespace {

constexpr int kQMin = -128;
constexpr int kQMax = 127;

double activate(Activation a, double v) {
  switch (a) {
    case Activation::None:
      return v;
    case Activation::Relu:
      return std::max(v, 0.0);
    case Activation::Relu6:
      return std::clamp(v, 0.0, 6.0);
    case Activation::Tanh:
      return std::tanh(v);
    case Activation::Logistic:
      return 1.0 / (1.0 + std::exp(-v));
  }
  return v;
}

bool fused(Activation a) { return a == Activation::None || a == Activation::Relu || a == Activation::Relu6; }

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
  }
};

// TFLite's asymmetric int8 parameters for a real range (widened to contain 0, which must be exact).
QParams asymmetric_params(Range r) {
  double lo = std::min(r.min, 0.0), hi = std::max(r.max, 0.0);
  if (hi - lo < 1e-8) hi = lo + 1e-8;  // a constant-zero tensor still needs a positive scale
  const float scale = static_cast<float>((hi - lo) / (kQMax - kQMin));
  const double zp_from_min = kQMin - lo / static_cast<double>(scale);
  int32_t zp;
  if (zp_from_min < kQMin)
    zp = kQMin;
  else if (zp_from_min > kQMax)
    zp = kQMax;
  else
    zp = static_cast<int32_t>(std::round(zp_from_min));
  return {scale, zp};
}

int32_t saturating_rounding_doubling_high_mul(int32_t a, int32_t b) {
  if (a == b && a == std::numeric_limits<int32_t>::min()) return std::numeric_limits<int32_t>::max();
  const int64_t ab = static_cast<int64_t>(a) * static_cast<int64_t>(b);
  const int64_t nudge = ab >= 0 ? (int64_t{1} << 30) : (1 - (int64_t{1} << 30));
  return static_cast<int32_t>((ab + nudge) / (int64_t{1} << 31));
}

int32_t rounding_divide_by_pot(int32_t x, int exponent) {
  const int32_t mask = static_cast<int32_t>((int64_t{1} << exponent) - 1);
  const int32_t remainder = x & mask;
  const int32_t threshold = (mask >> 1) + (x < 0 ? 1 : 0);
  return (x >> exponent) + (remainder > threshold ? 1 : 0);
}

int8_t clamp_q(int32_t v, int32_t lo = kQMin, int32_t hi = kQMax) { return static_cast<int8_t>(std::clamp(v, lo, hi)); }

}  // namespace

void quantize_multiplier(double m, int32_t* multiplier, int* shift) {
  if (m == 0) {
    *multiplier = 0;
    *shift = 0;
    return;
  }
  const double q = std::frexp(m, shift);
  int64_t q_fixed = static_cast<int64_t>(std::round(q * (int64_t{1} << 31)));
  if (q_fixed == (int64_t{1} << 31)) {
    q_fixed /= 2;
    ++*shift;
  }
  if (*shift < -31) {
    *shift = 0;
    q_fixed = 0;
  }
  *multiplier = static_cast<int32_t>(q_fixed);
}

int32_t multiply_by_quantized_multiplier(int32_t x, int32_t multiplier, int shift) {
  const int left = shift > 0 ? shift : 0;
  const int right = shift > 0 ? 0 : -shift;
  const int64_t shifted = static_cast<int64_t>(x) * (int64_t{1} << left);
  const int32_t sat = static_cast<int32_t>(
      std::clamp<int64_t>(shifted, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()));
  return rounding_divide_by_pot(saturating_rounding_doubling_high_mul(sat, multiplier), right);
}

int8_t quantize_value(float x, QParams q) {
  const double v = std::round(static_cast<double>(x) / q.scale) + q.zero_point;
  return clamp_q(static_cast<int32_t>(std::clamp(v, -1e9, 1e9)));
}

float dequantize_value(int8_t q, QParams p) { return static_cast<float>(q - p.zero_point) * p.scale; }

// Per input, the factor that maps the largest |x| over the calibration set to 1. (Clipping inputs to a
// quantile was tried: clipped rates and attitudes crash far starts.)
std::vector<float> input_prescale(std::span<const std::vector<float>> calibration, size_t n_in) {
  std::vector<float> prescale(n_in);
  for (size_t i = 0; i < n_in; ++i) {
    float r = 0;
    for (const auto& x : calibration) r = std::max(r, std::fabs(x[i]));
    prescale[i] = r > 1e-6f ? 1.0f / r : 1.0f;  // an input that is always 0 keeps its value
  }
  return prescale;
}

// The range of a tensor's values: min/max, or the (1 - q, q) quantiles when q < 1.
Range value_range(std::vector<float>& v, double q) {
  Range r;
  if (q >= 1) {
    for (float e : v) r.add(e);
    return r;
  }
  auto at = [&v](double p) {
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * double(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return double(v[k]);
  };
  r.add(at(1 - q));
  r.add(at(q));
  return r;
}

void check_calibration(std::span<const std::vector<float>> calibration, size_t n_in) {
  if (calibration.empty()) throw std::invalid_argument("quantize: the calibration set is empty");
  for (size_t s = 0; s < calibration.size(); ++s) {
    if (calibration[s].size() != n_in)
      throw std::invalid_argument("calibration sample " + std::to_string(s) + ": " +
                                  std::to_string(calibration[s].size()) + " values, the network takes " +
                                  std::to_string(n_in));
    for (float v : calibration[s])
      if (!std::isfinite(v))
        throw std::invalid_argument("calibration sample " + std::to_string(s) + ": value not finite");
  }
}

// All layers of a folded network to int8. `input_is_activation`: the input is a float layer's output
// (hybrid models), so its range follows activation_range_quantile, not the per-input scheme.
QuantizedNetwork quantize_folded(Network net, std::span<const std::vector<float>> calibration,
                                 const QuantizeOptions& options, bool input_is_activation) {
  const size_t n_in = static_cast<size_t>(net.input_size());
  const bool per_input = options.per_input_range && !input_is_activation;
  QuantizedNetwork q;
  if (per_input) {
    // Fold the factor out of the first layer: W x = (W diag(1/p)) (p x).
    q.input_prescale = input_prescale(calibration, n_in);
    DenseLayer& first = net.layers.front();
    for (int r = 0; r < first.out; ++r)
      for (int c = 0; c < first.in; ++c)
        first.weights[r * first.in + c] =
            static_cast<float>(double(first.weights[r * first.in + c]) / double(q.input_prescale[c]));
  }

  // Ranges of the input and of every FULLY_CONNECTED output (after its fused activation), in float math
  // on the folded network, as TFLite's calibrator sees them. Rare large values (far starts, crashes in the
  // calibration set) would otherwise set the step for all of them: activation_range_quantile.
  std::vector<float> in_values;
  std::vector<std::vector<float>> fc_values(net.layers.size());
  for (const auto& x : calibration) {
    std::vector<double> v(x.begin(), x.end());
    if (per_input)
      for (size_t i = 0; i < v.size(); ++i) v[i] = std::clamp(v[i] * q.input_prescale[i], -1.0, 1.0);
    else
      in_values.insert(in_values.end(), x.begin(), x.end());
    for (size_t l = 0; l < net.layers.size(); ++l) {
      const DenseLayer& d = net.layers[l];
      std::vector<double> y(d.out);
      for (int r = 0; r < d.out; ++r) {
        double acc = d.bias[r];
        for (int c = 0; c < d.in; ++c) acc += double(d.weights[r * d.in + c]) * v[c];
        fc_values[l].push_back(static_cast<float>(fused(d.act) ? activate(d.act, acc) : acc));
        y[r] = activate(d.act, acc);
      }
      v = std::move(y);
    }
  }
  Range in_range;
  if (per_input) {  // every input scaled onto [-1, 1]
    in_range.add(-1);
    in_range.add(1);
  } else {
    in_range = value_range(in_values, input_is_activation ? options.activation_range_quantile : 1.0);
  }
  std::vector<Range> fc_range(net.layers.size());
  for (size_t l = 0; l < net.layers.size(); ++l)
    fc_range[l] = value_range(fc_values[l], options.activation_range_quantile);
  if (options.clip_output_to_action_range && net.policy &&
      net.policy->action.size() == static_cast<size_t>(net.output_size()) && fused(net.layers.back().act)) {
    Range action;  // the union of the channels' ranges: the output tensor has one scale
    for (const Channel& c : net.policy->action) {
      action.add(c.min);
      action.add(c.max);
    }
    Range& out = fc_range.back();
    out.min = std::max(out.min, action.min);
    out.max = std::min(out.max, action.max);
    if (out.min > out.max) out = action;  // calibration never reached the range: keep the declared one
  }

  q.policy = net.policy;
  q.input = asymmetric_params(in_range);
  QParams prev = q.input;
  for (size_t l = 0; l < net.layers.size(); ++l) {
    const DenseLayer& d = net.layers[l];
    QuantizedLayer ql;
    ql.in = d.in;
    ql.out = d.out;
    ql.act = d.act;
    const int channels = options.per_channel ? d.out : 1;
    ql.weight_scales.assign(channels, 0.0f);
    for (int r = 0; r < d.out; ++r) {
      float& s = ql.weight_scales[options.per_channel ? r : 0];
      for (int c = 0; c < d.in; ++c) s = std::max(s, std::fabs(d.weights[r * d.in + c]));
    }
    for (float& s : ql.weight_scales) s = s > 0 ? s / 127.0f : 1.0f;
    ql.weights.resize(d.weights.size());
    for (int r = 0; r < d.out; ++r)
      for (int c = 0; c < d.in; ++c) {
        const double v = std::round(double(d.weights[r * d.in + c]) / ql.weight_scale(r));
        ql.weights[r * d.in + c] = static_cast<int8_t>(std::clamp(v, -127.0, 127.0));
      }
    ql.bias.resize(d.out);
    for (int r = 0; r < d.out; ++r) {
      const double bias_scale = double(prev.scale) * double(ql.weight_scale(r));
      const double v = std::round(double(d.bias[r]) / bias_scale);
      ql.bias[r] = static_cast<int32_t>(std::clamp(v, -2147483647.0, 2147483647.0));
    }
    ql.fc_output = asymmetric_params(fc_range[l]);
    if (d.act == Activation::Tanh) ql.act_output = QParams{1.0f / 128.0f, 0};
    if (d.act == Activation::Logistic) ql.act_output = QParams{1.0f / 256.0f, -128};
    prev = ql.output();
    q.layers.push_back(std::move(ql));
  }
  return q;
}

QuantizedNetwork quantize(const Network& net_in, std::span<const std::vector<float>> calibration,
                          const QuantizeOptions& options) {
  const Network net = fold_normalization(net_in);  // validates
  if (!(options.activation_range_quantile > 0.5 && options.activation_range_quantile <= 1))
    throw std::invalid_argument("quantize: activation_range_quantile " +
                                std::to_string(options.activation_range_quantile) + " is not in (0.5, 1]");
  if (options.float_layers < 0 || options.float_layers >= static_cast<int>(net.layers.size()))
    throw std::invalid_argument("quantize: float_layers " + std::to_string(options.float_layers) + " of a " +
                                std::to_string(net.layers.size()) + "-layer network (at least one layer must be int8)");
  check_calibration(calibration, static_cast<size_t>(net.input_size()));
  if (options.float_layers == 0) return quantize_folded(net, calibration, options, false);

  // Hybrid: the first layers stay float; the rest is calibrated on what they output.
  Network head, tail = net;
  head.layers.assign(net.layers.begin(), net.layers.begin() + options.float_layers);
  tail.layers.erase(tail.layers.begin(), tail.layers.begin() + options.float_layers);
  std::vector<std::vector<float>> hidden;
  hidden.reserve(calibration.size());
  for (const auto& x : calibration) {
    const std::vector<double> h = evaluate(head, x);
    hidden.emplace_back(h.begin(), h.end());
  }
  QuantizedNetwork q = quantize_folded(tail, hidden, options, true);
  q.float_layers = head.layers;
  return q;
}

std::vector<int8_t> evaluate_int8(const QuantizedNetwork& q, std::span<const int8_t> x) {
  if (x.size() != static_cast<size_t>(q.int8_input_size()))
    throw std::invalid_argument("evaluate_int8: " + std::to_string(x.size()) + " inputs given, the int8 layers take " +
                                std::to_string(q.int8_input_size()));
  std::vector<int8_t> v(x.begin(), x.end());
  QParams in = q.input;
  for (const QuantizedLayer& l : q.layers) {
    const QParams out = l.fc_output;
    int32_t act_min = kQMin, act_max = kQMax;
    if (l.act == Activation::Relu || l.act == Activation::Relu6)
      act_min = std::max(act_min, out.zero_point + static_cast<int32_t>(std::round(0.0f / out.scale)));
    if (l.act == Activation::Relu6)
      act_max = std::min(act_max, out.zero_point + static_cast<int32_t>(std::round(6.0f / out.scale)));
    std::vector<int8_t> y(l.out);
    for (int r = 0; r < l.out; ++r) {
      int32_t acc = l.bias[r];
      for (int c = 0; c < l.in; ++c) acc += (int32_t(v[c]) - in.zero_point) * int32_t(l.weights[r * l.in + c]);
      int32_t m;
      int shift;
      quantize_multiplier(double(in.scale) * double(l.weight_scale(r)) / double(out.scale), &m, &shift);
      const int32_t o = multiply_by_quantized_multiplier(acc, m, shift) + out.zero_point;
      y[r] = clamp_q(o, act_min, act_max);
    }
    if (l.act_output) {
      // TFLite's int8 TANH/LOGISTIC: a table over all 256 inputs, each entry computed in float.
      const QParams ao = *l.act_output;
      const float inverse = 1.0f / ao.scale;
      for (int8_t& e : y) {
        const float real = out.scale * static_cast<float>(int32_t(e) - out.zero_point);
        const float t = l.act == Activation::Tanh ? std::tanh(real) : 1.0f / (1.0f + std::exp(-real));
        e = clamp_q(static_cast<int32_t>(std::round(t * inverse) + ao.zero_point));
      }
    }
    in = l.output();
    v = std::move(y);
  }
  return v;
}

std::vector<float> evaluate_quantized(const QuantizedNetwork& q, std::span<const float> x_in) {
  std::vector<float> x(x_in.begin(), x_in.end());
  if (!q.float_layers.empty()) {  // float32, as the engine runs them
    for (const DenseLayer& d : q.float_layers) {
      if (x.size() != static_cast<size_t>(d.in))
        throw std::invalid_argument("evaluate_quantized: " + std::to_string(x.size()) +
                                    " inputs given, the float layer takes " + std::to_string(d.in));
      std::vector<float> y(d.out);
      for (int r = 0; r < d.out; ++r) {
        float acc = d.bias[r];
        for (int c = 0; c < d.in; ++c) acc += d.weights[r * d.in + c] * x[c];
        y[r] = static_cast<float>(activate(d.act, acc));
      }
      x = std::move(y);
    }
  }
  std::vector<int8_t> xi(x.size());
  for (size_t i = 0; i < x.size(); ++i)
    xi[i] = quantize_value(q.input_prescale.empty() ? x[i] : x[i] * q.input_prescale[i], q.input);
  const std::vector<int8_t> yi = evaluate_int8(q, xi);
  std::vector<float> y(yi.size());
  for (size_t i = 0; i < yi.size(); ++i) y[i] = dequantize_value(yi[i], q.output());
  return y;
}

}  // namespace nnfc::exporter
