// The trainer's hand-off network (learn/dense_net.h, header-only) as an export Network. The trainer's
// output clip to [-1, 1] is not part of the exported graph: the flight side clips actions itself
// (CONVENTIONS.md), so the .tflite gives the raw network output, as the PX4 policies do.
#pragma once
#include <stdexcept>
#include <string>

#include "export/network.h"
#include "learn/dense_net.h"

namespace nnfc::exporter {

inline Network from_dense_net(const learn::DenseNet& net) {
  Network out;
  for (size_t l = 0; l < net.layers.size(); ++l) {
    const learn::DenseLayer& s = net.layers[l];
    DenseLayer d;
    d.in = s.in;
    d.out = s.out;
    d.weights = s.weight;
    d.bias = s.bias;
    switch (s.act) {
      case learn::Activation::None:
        d.act = Activation::None;
        break;
      case learn::Activation::Relu:
        d.act = Activation::Relu;
        break;
      case learn::Activation::Tanh:
        d.act = Activation::Tanh;
        break;
      case learn::Activation::Elu:
        throw std::invalid_argument("layer " + std::to_string(l) +
                                    ": ELU is not among the exported activations (none, relu, relu6, tanh, logistic)");
    }
    out.layers.push_back(std::move(d));
  }
  validate(out);
  return out;
}

}  // namespace nnfc::exporter
