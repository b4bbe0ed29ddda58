#include "export/weights_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "export/tflite_reader.h"

namespace nnfc::exporter {

namespace {

std::string at(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

std::vector<float> floats(const YAML::Node& n, const std::string& key, const std::string& where, size_t expect) {
  if (!n) throw std::invalid_argument(where + ": missing key '" + key + "'");
  if (!n.IsSequence()) throw std::invalid_argument(where + "." + key + at(n) + ": expected a list of numbers");
  if (n.size() != expect)
    throw std::invalid_argument(where + "." + key + at(n) + ": expected " + std::to_string(expect) + " values, got " +
                                std::to_string(n.size()));
  std::vector<float> v;
  v.reserve(expect);
  for (size_t i = 0; i < n.size(); ++i) {
    float f;
    try {
      f = n[i].as<float>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(where + "." + key + "[" + std::to_string(i) + "]" + at(n[i]) + ": not a number");
    }
    if (!std::isfinite(f))
      throw std::invalid_argument(where + "." + key + "[" + std::to_string(i) + "]" + at(n[i]) +
                                  ": not a finite float");
    v.push_back(f);
  }
  return v;
}

int positive_int(const YAML::Node& n, const std::string& key, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v) throw std::invalid_argument(where + ": missing key '" + key + "'");
  int i;
  try {
    i = v.as<int>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(where + "." + key + at(v) + ": not an integer");
  }
  if (i <= 0 || i > 1 << 20) throw std::invalid_argument(where + "." + key + at(v) + ": must be in 1..1048576");
  return i;
}

Affine affine(const YAML::Node& n, const std::string& where, size_t size) {
  if (!n.IsMap()) throw std::invalid_argument(where + at(n) + ": expected {offset: [...], scale: [...]}");
  return Affine{floats(n["offset"], "offset", where, size), floats(n["scale"], "scale", where, size)};
}

void append_list(std::string& s, const float* v, size_t n) {
  s += '[';
  for (size_t i = 0; i < n; ++i) {
    if (i) s += ", ";
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v[i]);  // shortest float round trip
    s.append(buf, r.ptr);
  }
  s += ']';
}

}  // namespace

Network parse_weights(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(where + ": expected a mapping with 'format: nnfc-weights'");
  if (!root["format"] || root["format"].as<std::string>() != "nnfc-weights")
    throw std::invalid_argument(where + ": missing 'format: nnfc-weights' (not an nnfc weights file)");
  if (!root["version"] || root["version"].as<std::string>() != "1")
    throw std::invalid_argument(where + ": missing or unsupported 'version' (expected 1)");
  const YAML::Node layers = root["layers"];
  if (!layers || !layers.IsSequence() || layers.size() == 0)
    throw std::invalid_argument(where + ": 'layers' must be a non-empty list");
  Network net;
  for (size_t l = 0; l < layers.size(); ++l) {
    const std::string w = where + ": layers[" + std::to_string(l) + "]";
    const YAML::Node n = layers[l];
    if (!n.IsMap()) throw std::invalid_argument(w + at(n) + ": expected a mapping");
    DenseLayer d;
    d.in = positive_int(n, "in", w);
    d.out = positive_int(n, "out", w);
    if (l > 0 && d.in != net.layers.back().out)
      throw std::invalid_argument(w + ".in" + at(n["in"]) + ": " + std::to_string(d.in) +
                                  " but the previous layer has out = " + std::to_string(net.layers.back().out));
    const YAML::Node act = n["activation"];
    if (!act) throw std::invalid_argument(w + ": missing key 'activation'");
    const auto a = parse_activation(act.as<std::string>());
    if (!a)
      throw std::invalid_argument(w + ".activation" + at(act) + ": '" + act.as<std::string>() +
                                  "' is not one of none, relu, relu6, tanh, logistic");
    d.act = *a;
    const YAML::Node rows = n["weights"];
    if (!rows) throw std::invalid_argument(w + ": missing key 'weights'");
    if (!rows.IsSequence() || rows.size() != static_cast<size_t>(d.out))
      throw std::invalid_argument(w + ".weights" + at(rows) + ": expected " + std::to_string(d.out) + " rows of " +
                                  std::to_string(d.in) + " values");
    for (int r = 0; r < d.out; ++r) {
      const auto row = floats(rows[r], "weights[" + std::to_string(r) + "]", w, static_cast<size_t>(d.in));
      d.weights.insert(d.weights.end(), row.begin(), row.end());
    }
    d.bias = floats(n["bias"], "bias", w, static_cast<size_t>(d.out));
    net.layers.push_back(std::move(d));
  }
  if (root["input_normalization"])
    net.input_norm = affine(root["input_normalization"], where + ": input_normalization", net.input_size());
  if (root["output_normalization"])
    net.output_norm = affine(root["output_normalization"], where + ": output_normalization", net.output_size());
  if (root["policy"]) net.policy = policy_spec_from_yaml(root["policy"], where + ": policy");
  try {
    validate(net);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  return net;
}

Network load_weights(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file(path);
  return parse_weights(std::string(bytes.begin(), bytes.end()), path);
}

std::string format_weights(const Network& net) {
  validate(net);
  std::string s = "# nnfc weights file (export/weights_file.h)\nformat: nnfc-weights\nversion: 1\n";
  auto norm = [&](const char* key, const Affine& a) {
    s += std::string(key) + ":\n  offset: ";
    append_list(s, a.offset.data(), a.offset.size());
    s += "\n  scale: ";
    append_list(s, a.scale.data(), a.scale.size());
    s += "\n";
  };
  if (net.input_norm) norm("input_normalization", *net.input_norm);
  if (net.output_norm) norm("output_normalization", *net.output_norm);
  s += "layers:\n";
  for (const DenseLayer& d : net.layers) {
    s += "  - in: " + std::to_string(d.in) + "\n    out: " + std::to_string(d.out) +
         "\n    activation: " + activation_name(d.act) + "\n    weights:\n";
    for (int r = 0; r < d.out; ++r) {
      s += "      - ";
      append_list(s, d.weights.data() + size_t(r) * d.in, static_cast<size_t>(d.in));
      s += "\n";
    }
    s += "    bias: ";
    append_list(s, d.bias.data(), d.bias.size());
    s += "\n";
  }
  if (net.policy) s += "policy: " + to_json(*net.policy) + "\n";
  return s;
}

void save_weights(const std::string& path, const Network& net) { write_file(path, format_weights(net)); }

}  // namespace nnfc::exporter
