#include "export/network.h"

#include <cmath>
#include <stdexcept>

namespace nnfc::exporter {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::None:
      return "none";
    case Activation::Relu:
      return "relu";
    case Activation::Relu6:
      return "relu6";
    case Activation::Tanh:
      return "tanh";
    case Activation::Logistic:
      return "logistic";
  }
  return "?";
}

std::optional<Activation> parse_activation(std::string_view s) {
  for (Activation a : {Activation::None, Activation::Relu, Activation::Relu6, Activation::Tanh, Activation::Logistic})
    if (s == activation_name(a)) return a;
  return std::nullopt;
}

namespace {

void check_finite(const std::vector<float>& v, const std::string& what) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw std::invalid_argument(what + "[" + std::to_string(i) + "] is not finite");
}

void check_affine(const Affine& a, int size, const std::string& what) {
  if (a.offset.size() != static_cast<size_t>(size) || a.scale.size() != static_cast<size_t>(size))
    throw std::invalid_argument(what + ": offset and scale need " + std::to_string(size) + " values, got " +
                                std::to_string(a.offset.size()) + " and " + std::to_string(a.scale.size()));
  check_finite(a.offset, what + ".offset");
  check_finite(a.scale, what + ".scale");
}

double activate(Activation a, double v) {
  switch (a) {
    case Activation::None:
      return v;
    case Activation::Relu:
      return v > 0 ? v : 0;
    case Activation::Relu6:
      return v < 0 ? 0 : (v > 6 ? 6 : v);
    case Activation::Tanh:
      return std::tanh(v);
    case Activation::Logistic:
      return 1.0 / (1.0 + std::exp(-v));
  }
  return v;
}

}  // namespace

void validate(const Network& net) {
  if (net.layers.empty()) throw std::invalid_argument("network has no layers");
  for (size_t l = 0; l < net.layers.size(); ++l) {
    const DenseLayer& d = net.layers[l];
    const std::string name = "layers[" + std::to_string(l) + "]";
    if (d.in <= 0 || d.out <= 0)
      throw std::invalid_argument(name + ": in and out must be positive (got " + std::to_string(d.in) + ", " +
                                  std::to_string(d.out) + ")");
    if (l > 0 && d.in != net.layers[l - 1].out)
      throw std::invalid_argument(name + ": in = " + std::to_string(d.in) +
                                  " but the previous layer has out = " + std::to_string(net.layers[l - 1].out));
    if (d.weights.size() != static_cast<size_t>(d.in) * static_cast<size_t>(d.out))
      throw std::invalid_argument(name + ".weights: expected " + std::to_string(d.in * d.out) + " values (" +
                                  std::to_string(d.out) + " x " + std::to_string(d.in) + "), got " +
                                  std::to_string(d.weights.size()));
    if (d.bias.size() != static_cast<size_t>(d.out))
      throw std::invalid_argument(name + ".bias: expected " + std::to_string(d.out) + " values, got " +
                                  std::to_string(d.bias.size()));
    check_finite(d.weights, name + ".weights");
    check_finite(d.bias, name + ".bias");
  }
  if (net.input_norm) check_affine(*net.input_norm, net.input_size(), "input_normalization");
  if (net.output_norm) check_affine(*net.output_norm, net.output_size(), "output_normalization");
  if (net.policy) {
    if (!net.policy->observation.empty() && net.policy->observation.size() != static_cast<size_t>(net.input_size()))
      throw std::invalid_argument("policy.observation has " + std::to_string(net.policy->observation.size()) +
                                  " entries, the network takes " + std::to_string(net.input_size()) + " inputs");
    if (!net.policy->action.empty() && net.policy->action.size() != static_cast<size_t>(net.output_size()))
      throw std::invalid_argument("policy.action has " + std::to_string(net.policy->action.size()) +
                                  " entries, the network gives " + std::to_string(net.output_size()) + " outputs");
  }
}

Network fold_normalization(const Network& net) {
  validate(net);
  Network out = net;
  out.input_norm.reset();
  out.output_norm.reset();
  if (net.input_norm) {
    // W ((x - o) * s) + b = (W diag(s)) x + (b - W diag(s) o), accumulated in double.
    DenseLayer& d = out.layers.front();
    const Affine& a = *net.input_norm;
    for (int r = 0; r < d.out; ++r) {
      double b = d.bias[r];
      for (int c = 0; c < d.in; ++c) {
        const double w = static_cast<double>(d.weights[r * d.in + c]) * a.scale[c];
        b -= w * a.offset[c];
        d.weights[r * d.in + c] = static_cast<float>(w);
      }
      d.bias[r] = static_cast<float>(b);
    }
  }
  if (net.output_norm) {
    DenseLayer& d = out.layers.back();
    if (d.act != Activation::None)
      throw std::invalid_argument(
          std::string("output_normalization cannot be folded into a last layer with activation ") +
          activation_name(d.act) + " (it must be none)");
    const Affine& a = *net.output_norm;
    for (int r = 0; r < d.out; ++r) {
      for (int c = 0; c < d.in; ++c)
        d.weights[r * d.in + c] = static_cast<float>(double(d.weights[r * d.in + c]) * a.scale[r]);
      d.bias[r] = static_cast<float>(double(d.bias[r]) * a.scale[r] + a.offset[r]);
    }
  }
  return out;
}

std::vector<double> evaluate(const Network& net, std::span<const float> x) {
  if (x.size() != static_cast<size_t>(net.input_size()))
    throw std::invalid_argument("evaluate: " + std::to_string(x.size()) + " inputs given, the network takes " +
                                std::to_string(net.input_size()));
  std::vector<double> v(x.begin(), x.end());
  if (net.input_norm)
    for (size_t i = 0; i < v.size(); ++i) v[i] = (v[i] - net.input_norm->offset[i]) * net.input_norm->scale[i];
  for (const DenseLayer& d : net.layers) {
    std::vector<double> y(d.out);
    for (int r = 0; r < d.out; ++r) {
      double acc = d.bias[r];
      for (int c = 0; c < d.in; ++c) acc += static_cast<double>(d.weights[r * d.in + c]) * v[c];
      y[r] = activate(d.act, acc);
    }
    v = std::move(y);
  }
  if (net.output_norm)
    for (size_t i = 0; i < v.size(); ++i) v[i] = v[i] * net.output_norm->scale[i] + net.output_norm->offset[i];
  return v;
}

}  // namespace nnfc::exporter
