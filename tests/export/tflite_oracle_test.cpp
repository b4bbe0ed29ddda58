// export/'s models in the real TensorFlow Lite interpreter (tests/oracles/tflite_run.js), compared with
// a plain double-precision evaluation of the network (float models) and with TFLite's integer
// arithmetic as export/quantize.h reproduces it (int8 models). The harness itself is checked first on
// models this project did not write, so a broken oracle cannot pass silently.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "oracle.h"
#include "test_networks.h"
#if NNFC_TEST_HAVE_NN
#include "nn_runner.h"
#endif

namespace nnfc {
namespace {

using exporter::Activation;
using test::LayerSpec;

const std::string kTestdata = std::string(NNFC_TESTDATA) + "/tflite/";

// The engines every exported model runs in: the real TFLite interpreter, and nnfc's own (firmware/nn)
// when it is part of the build.
struct EngineRun {
  std::string name;
  std::vector<std::vector<double>> out;
};
std::vector<EngineRun> run_engines(const std::vector<uint8_t>& model, const std::vector<std::vector<double>>& inputs) {
  std::vector<EngineRun> runs{{"tflite", test::run_tflite_oracle(model, inputs)}};
#if NNFC_TEST_HAVE_NN
  runs.push_back({"nn", test::run_nn(model, inputs)});
#endif
  return runs;
}

TEST(TfliteOracle, HelloWorldFloatGivesTflmValues) {
  const std::string m = kTestdata + "hello_world_float.tflite";
  const auto out = test::run_tflite_oracle(m, {{0.0}, {1.0}, {3.0}, {5.0}});
  EXPECT_NEAR(out[0][0], 0.0264, 1e-4);
  EXPECT_NEAR(out[1][0], 0.8630436, 1e-6);
  EXPECT_NEAR(out[2][0], 0.1276, 1e-4);
  EXPECT_NEAR(out[3][0], -0.9565, 1e-4);
}

TEST(TfliteOracle, HelloWorldInt8GivesExactOutputs) {
  const auto out = test::run_tflite_oracle(kTestdata + "hello_world_int8.tflite", {{-96}, {-63}, {-34}, {0}});
  EXPECT_EQ(out[0][0], 89);
  EXPECT_EQ(out[1][0], 125);
  EXPECT_EQ(out[2][0], 93);
  EXPECT_EQ(out[3][0], 4);
}

TEST(TfliteOracle, RejectsAFileThatIsNotAModel) {
  test::TempDir d;
  exporter::write_file(d.path("junk.tflite"), std::string(64, 'x'));
  EXPECT_THROW(test::run_tflite_oracle(d.path("junk.tflite"), {{1.0}}), std::runtime_error);
}

// The PX4 policies: oracle and our own reader (evaluated in double) both give policy_golden.json.
TEST(TfliteOracle, Px4PoliciesGiveGoldenOutputsInOracleAndReader) {
  const YAML::Node golden = YAML::LoadFile(kTestdata + "policy_golden.json");
  int checked = 0;
  for (const char* model : {"px4_x500_e2e_15088.tflite", "px4_fork_e2e_tanh_15248.tflite"}) {
    const auto bytes = exporter::read_file(kTestdata + model);
    const exporter::Network net = exporter::network_from_tflite(bytes, model);
    for (const auto& kv : golden["models"][model]) {
      const std::string name = kv.first.as<std::string>();
      const auto in = golden["inputs"][name].as<std::vector<double>>();
      const auto want = kv.second.as<std::vector<double>>();
      const auto oracle = test::run_tflite_oracle(kTestdata + model, {in}).at(0);
      const std::vector<float> inf(in.begin(), in.end());
      const auto ours = exporter::evaluate(net, inf);
      ASSERT_EQ(oracle.size(), want.size());
      ASSERT_EQ(ours.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_NEAR(oracle[i], want[i], 1e-5) << model << " " << name << " [" << i << "]";
        EXPECT_NEAR(ours[i], want[i], 1e-5) << model << " " << name << " [" << i << "]";
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

struct Case {
  const char* name;
  int in;
  std::vector<LayerSpec> layers;
  bool normalize = false;
};

std::vector<Case> cases() {
  return {
      {"relu_3_8_2", 3, {{8, Activation::Relu}, {2, Activation::None}}},
      {"policy_15_64_32_4_tanh", 15, {{64, Activation::Relu}, {32, Activation::Relu}, {4, Activation::Tanh}}},
      {"tanh_logistic_5_16_16_3", 5, {{16, Activation::Tanh}, {16, Activation::Logistic}, {3, Activation::None}}},
      {"relu6_7_10_1_logistic", 7, {{10, Activation::Relu6}, {1, Activation::Logistic}}},
      {"normalized_1_16_16_1", 1, {{16, Activation::Relu}, {16, Activation::Relu}, {1, Activation::None}}, true},
      {"single_layer_4_6", 4, {{6, Activation::None}}},
  };
}

exporter::Network make(const Case& c, unsigned seed) {
  exporter::Network net = test::random_network(c.in, c.layers, seed);
  if (c.normalize) {
    net.input_norm = exporter::Affine{std::vector<float>(c.in, 0.5f), std::vector<float>(c.in, 1.7f)};
    const int n = net.output_size();
    net.output_norm = exporter::Affine{std::vector<float>(n, -0.25f), std::vector<float>(n, 3.0f)};
  }
  return net;
}

// |a - b| <= 1e-6 relative to |b|, with a floor of 1 so outputs near 0 are compared absolutely.
void expect_float_close(const std::vector<std::vector<double>>& got, const std::vector<std::vector<double>>& want,
                        const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  double worst = 0;
  for (size_t s = 0; s < got.size(); ++s) {
    ASSERT_EQ(got[s].size(), want[s].size()) << what;
    for (size_t i = 0; i < got[s].size(); ++i) {
      const double rel = std::fabs(got[s][i] - want[s][i]) / std::max(1.0, std::fabs(want[s][i]));
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-6) << what << " sample " << s << " output " << i << ": " << got[s][i] << " vs " << want[s][i];
    }
  }
  std::printf("  %-40s worst relative difference %.3g\n", what.c_str(), worst);
}

TEST(ExportOracle, FloatModelsAgreeWithDoubleReference) {
  unsigned seed = 1;
  for (const Case& c : cases()) {
    const exporter::Network net = make(c, seed++);
    const auto bytes = exporter::write_tflite(net);
    const auto inputs = test::random_inputs(c.in, 200, seed++);
    std::vector<std::vector<double>> ref;
    for (const auto& x : inputs) ref.push_back(exporter::evaluate(net, x));
    const auto runs = run_engines(bytes, test::to_double(inputs));
    for (const EngineRun& r : runs) expect_float_close(r.out, ref, std::string(c.name) + " " + r.name + " vs double");
    if (runs.size() > 1) {
      expect_float_close(runs[1].out, runs[0].out, std::string(c.name) + " nn vs tflite");
    }
  }
}

// TFLite's int8 TANH/LOGISTIC table entry for an int8 FULLY_CONNECTED output q (written out here so
// the check does not lean on the code under test).
int table_activation(const exporter::QuantizedLayer& l, int q) {
  const double real = double(l.fc_output.scale) * (q - l.fc_output.zero_point);
  const double f = l.act == Activation::Tanh ? std::tanh(real) : 1 / (1 + std::exp(-real));
  return std::clamp(int(std::lround(f / l.act_output->scale)) + l.act_output->zero_point, -128, 127);
}

// int8, one layer at a time: each layer alone (with the quantization it has inside its network) on
// random int8 inputs over the whole range, in the engines and in TFLite's integer arithmetic as
// export/quantize.h reproduces it. FULLY_CONNECTED (with fused relu/relu6): every output within 1 LSB.
// A TANH/LOGISTIC after it maps a 1 LSB difference of its input to up to scale_fc * slope / scale_out
// output LSB, so there the engine's output must be within 1 LSB of the table at one of the FC outputs
// within 1 LSB of ours.
TEST(ExportOracle, Int8LayersAgreeToOneLsb) {
  unsigned seed = 100;
  for (const Case& c : cases()) {
    for (bool per_channel : {true, false}) {
      const exporter::Network net = make(c, seed++);
      exporter::QuantizeOptions opts;
      opts.per_channel = per_channel;
      const exporter::QuantizedNetwork q = exporter::quantize(net, test::random_inputs(c.in, 500, seed++), opts);
      exporter::QParams in = q.input;
      for (size_t l = 0; l < q.layers.size(); ++l) {
        const exporter::QuantizedLayer& layer = q.layers[l];
        const bool table = layer.act_output.has_value();
        exporter::QuantizedNetwork fc_only;  // the FULLY_CONNECTED op alone
        fc_only.input = in;
        fc_only.layers = {layer};
        if (table) {
          fc_only.layers[0].act = Activation::None;
          fc_only.layers[0].act_output.reset();
        }
        exporter::QuantizedNetwork whole = fc_only;
        whole.layers = {layer};
        in = layer.output();
        std::mt19937 rng(seed++);
        std::uniform_int_distribution<int> u(-128, 127);
        std::vector<std::vector<double>> xs;
        for (int s = 0; s < 200; ++s) {
          std::vector<double> x(fc_only.input_size());
          for (double& v : x) v = u(rng);
          xs.push_back(x);
        }
        const auto runs_fc = run_engines(exporter::write_tflite(fc_only, {.int8_io = true}), xs);
        const auto runs = table ? run_engines(exporter::write_tflite(whole, {.int8_io = true}), xs) : runs_fc;
        const std::string what = std::string(c.name) + (per_channel ? " per-channel" : " per-tensor") + " layer " +
                                 std::to_string(l) + " (" + exporter::activation_name(layer.act) + ")";
        int off = 0;
        for (size_t s = 0; s < xs.size(); ++s) {
          const std::vector<int8_t> x8(xs[s].begin(), xs[s].end());
          const auto want_fc = exporter::evaluate_int8(fc_only, x8);
          for (size_t e = 0; e < runs.size(); ++e) {
            ASSERT_EQ(runs[e].out[s].size(), want_fc.size());
            for (size_t i = 0; i < want_fc.size(); ++i) {
              const double d = std::fabs(runs_fc[e].out[s][i] - want_fc[i]);
              EXPECT_LE(d, 1.0) << runs[e].name << " " << what << " FULLY_CONNECTED sample " << s << " output " << i;
              off += e == 0 && d != 0;
              if (!table) continue;
              bool near = false;
              for (int k = -1; k <= 1; ++k)
                near |=
                    std::fabs(runs[e].out[s][i] - table_activation(layer, std::clamp(want_fc[i] + k, -128, 127))) <= 1;
              EXPECT_TRUE(near) << runs[e].name << " " << what << " sample " << s << " output " << i << ": "
                                << runs[e].out[s][i] << ", FC output " << int(want_fc[i]);
            }
          }
        }
        std::printf("  %-50s FULLY_CONNECTED: %4d of %5zu outputs 1 LSB off (tflite vs reference)\n", what.c_str(), off,
                    xs.size() * fc_only.output_size());
      }
    }
  }
}

// int8, whole networks with float I/O (QUANTIZE ... DEQUANTIZE, the default) and with int8 I/O. The
// real interpreter runs int8 FULLY_CONNECTED through XNNPACK, which requantizes in float: a 1 LSB
// difference in a hidden layer can grow through the next layer's weights, so end to end almost all
// outputs agree within 1 LSB and none is further than a few. Also int8 against the float network, so a
// self-consistent but useless quantization fails.
TEST(ExportOracle, Int8NetworksAgreeWithIntegerReference) {
  unsigned seed = 300;
  for (const Case& c : cases()) {
    const exporter::Network net = make(c, seed++);
    const exporter::QuantizedNetwork q = exporter::quantize(net, test::random_inputs(c.in, 2000, seed++));
    const auto inputs = test::random_inputs(c.in, 300, seed++, -1.9f, 1.9f);

    std::vector<std::vector<double>> qin;
    for (const auto& x : inputs) {
      std::vector<double> v;
      for (float e : x) v.push_back(exporter::quantize_value(e, q.input));
      qin.push_back(v);
    }
    const auto runs8 = run_engines(exporter::write_tflite(q, {.int8_io = true}), qin);
    const auto runsf = run_engines(exporter::write_tflite(q), test::to_double(inputs));
    const float lsb = q.output().scale;
    int total = 0, within1 = 0;
    double worst_lsb = 0, worst_vs_float = 0, out_range = 0;
    for (size_t s = 0; s < inputs.size(); ++s) {
      const std::vector<int8_t> x8(qin[s].begin(), qin[s].end());
      const auto want8 = exporter::evaluate_int8(q, x8);
      const auto wantf = exporter::evaluate_quantized(q, inputs[s]);
      const auto real = exporter::evaluate(net, inputs[s]);
      for (size_t e = 0; e < runs8.size(); ++e) {
        for (size_t i = 0; i < want8.size(); ++i) {
          const double d8 = std::fabs(runs8[e].out[s][i] - want8[i]);
          const double df = std::fabs(runsf[e].out[s][i] - wantf[i]) / lsb;
          for (double d : {d8, df}) {
            ++total;
            within1 += d <= 1.0001;
            worst_lsb = std::max(worst_lsb, d);
          }
          worst_vs_float = std::max(worst_vs_float, std::fabs(runsf[e].out[s][i] - real[i]));
          out_range = std::max(out_range, std::fabs(real[i]));
        }
      }
    }
    EXPECT_GE(within1, 0.98 * total) << c.name;
    EXPECT_LE(worst_lsb, 4.0001) << c.name;
    EXPECT_LE(worst_vs_float, 0.05 * std::max(out_range, 1.0)) << c.name;
    std::printf(
        "  %-28s %d of %d outputs within 1 LSB, worst %.0f LSB; int8 vs float worst %.4f (|y| <= %.2f, LSB %.4g)\n",
        c.name, within1, total, worst_lsb, worst_vs_float, out_range, lsb);
  }
}

// The flight schemes of `nnfc export --int8` (quantize.h): per-input ranges (a float MUL before
// QUANTIZE) and the hybrid (first layer float32). Inputs span ranges 30x apart, as an observation's
// rotation entries, position error and rates do. Each model runs in the engines as export/ computes it, and each
// scheme must beat TFLite's one-range scheme against the float network: what they exist for.
TEST(ExportOracle, Int8FlightSchemesAgreeWithReferenceAndBeatOneInputRange) {
  unsigned seed = 500;
  for (const Case& c : cases()) {
    if (c.layers.size() < 2 || c.in < 3) continue;  // the hybrid needs a layer after the float one
    const exporter::Network net = make(c, seed++);
    auto spread = [&c](std::vector<std::vector<float>> xs) {
      for (auto& x : xs)
        for (int i = 0; i < c.in; ++i) x[i] *= std::pow(3.0f, float(i % 4) - 1.0f) / 3.0f;  // 0.11 ... 3
      return xs;
    };
    const auto calibration = spread(test::random_inputs(c.in, 2000, seed++));
    const auto inputs = spread(test::random_inputs(c.in, 300, seed++, -0.9f, 0.9f));

    auto error_vs_float = [&](const exporter::QuantizedNetwork& q) {
      double sum = 0;
      for (const auto& x : inputs) {
        const auto want = exporter::evaluate(net, x);
        const auto got = exporter::evaluate_quantized(q, x);
        for (size_t i = 0; i < want.size(); ++i) sum += std::fabs(got[i] - want[i]);
      }
      return sum;
    };
    const double one_range = error_vs_float(exporter::quantize(net, calibration));

    exporter::QuantizeOptions per_input;
    per_input.per_input_range = true;
    for (const exporter::QuantizeOptions& opts : {per_input, exporter::QuantizeOptions::flight_quality()}) {
      const exporter::QuantizedNetwork q = exporter::quantize(net, calibration, opts);
      const char* scheme = opts.float_layers ? "hybrid" : "per-input";
      EXPECT_EQ(q.float_layers.size(), size_t(opts.float_layers)) << c.name;
      EXPECT_EQ(q.input_prescale.empty(), !opts.per_input_range) << c.name;
      const auto runs = run_engines(exporter::write_tflite(q), test::to_double(inputs));
      const float lsb = q.output().scale;
      double worst_lsb = 0;
      std::string worst_engine;
      for (const EngineRun& e : runs)
        for (size_t s = 0; s < inputs.size(); ++s) {
          const auto want = exporter::evaluate_quantized(q, inputs[s]);
          for (size_t i = 0; i < want.size(); ++i)
            if (std::fabs(e.out[s][i] - want[i]) / lsb > worst_lsb) {
              worst_lsb = std::fabs(e.out[s][i] - want[i]) / lsb;
              worst_engine = e.name;
            }
        }
      const double err = error_vs_float(q);
      std::printf("  %-28s %-9s worst %.0f LSB between engines and reference; |int8 - float| %.3g of one range's\n",
                  c.name, scheme, worst_lsb, err / one_range);
      EXPECT_LE(worst_lsb, 4.0001) << c.name << " " << scheme << " in " << worst_engine;
      EXPECT_LT(err, one_range) << c.name << " " << scheme;
    }
  }
}

}  // namespace
}  // namespace nnfc
