// The weights file, the policy spec metadata, normalization folding and the dense-network reader.
#include <gtest/gtest.h>

#include <cmath>

#include "export/network.h"
#include "export/policy_spec.h"
#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "export/weights_file.h"
#include "test_networks.h"

namespace nnfc {
namespace {

using exporter::Activation;

exporter::Network sample_network() {
  exporter::Network net =
      test::random_network(3, {{5, Activation::Relu}, {4, Activation::Tanh}, {2, Activation::None}}, 11);
  net.input_norm = exporter::Affine{{0.1f, -0.2f, 0.3f}, {2.0f, 0.5f, 1.25f}};
  net.output_norm = exporter::Affine{{1.0f, -1.0f}, {0.5f, 4.0f}};
  net.policy = exporter::x500_policy_spec();
  net.policy->observation.resize(3);
  net.policy->action.resize(2);
  return net;
}

void expect_same_network(const exporter::Network& a, const exporter::Network& b) {
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (size_t l = 0; l < a.layers.size(); ++l) {
    EXPECT_EQ(a.layers[l].in, b.layers[l].in);
    EXPECT_EQ(a.layers[l].out, b.layers[l].out);
    EXPECT_EQ(a.layers[l].act, b.layers[l].act);
    EXPECT_EQ(a.layers[l].weights, b.layers[l].weights);  // bit-exact floats
    EXPECT_EQ(a.layers[l].bias, b.layers[l].bias);
  }
}

TEST(WeightsFile, RoundTripsExactly) {
  const exporter::Network net = sample_network();
  const exporter::Network back = exporter::parse_weights(exporter::format_weights(net), "mem");
  expect_same_network(net, back);
  ASSERT_TRUE(back.input_norm && back.output_norm && back.policy);
  EXPECT_EQ(back.input_norm->offset, net.input_norm->offset);
  EXPECT_EQ(back.output_norm->scale, net.output_norm->scale);
  EXPECT_EQ(*back.policy, *net.policy);
}

std::string error_of(const std::string& text) {
  try {
    exporter::parse_weights(text, "w.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(WeightsFile, BadInputNamesFileAndKey) {
  const std::string head = "format: nnfc-weights\nversion: 1\n";
  EXPECT_NE(error_of("layers: []").find("format: nnfc-weights"), std::string::npos);
  EXPECT_NE(error_of(head + "layers: []").find("'layers' must be a non-empty list"), std::string::npos);
  EXPECT_NE(error_of(head + "layers:\n  - {in: 2, out: 1, activation: relu, weights: [[1, 2, 3]], bias: [0]}")
                .find("w.yaml: layers[0].weights[0] (line 4): expected 2 values, got 3"),
            std::string::npos);
  EXPECT_NE(error_of(head + "layers:\n  - {in: 2, out: 1, activation: elu, weights: [[1, 2]], bias: [0]}")
                .find("layers[0].activation (line 4): 'elu' is not one of"),
            std::string::npos);
  EXPECT_NE(error_of(head + "layers:\n  - {in: 2, out: 1, activation: none, weights: [[1, x]], bias: [0]}")
                .find("layers[0].weights[0][1] (line 4): not a number"),
            std::string::npos);
  EXPECT_NE(error_of(head + "layers:\n  - {in: 2, out: 1, activation: none, weights: [[1, 2]], bias: [0]}\n"
                            "  - {in: 3, out: 1, activation: none, weights: [[1, 2, 3]], bias: [0]}")
                .find("layers[1].in (line 5): 3 but the previous layer has out = 1"),
            std::string::npos);
  EXPECT_NE(error_of(head + "layers:\n  - {in: 1, out: 1, activation: none, weights: [[.nan]], bias: [0]}")
                .find("not a finite float"),
            std::string::npos);
  EXPECT_NE(error_of("{unclosed").find("w.yaml: not valid YAML"), std::string::npos);
}

TEST(Normalization, FoldingGivesTheSameFunction) {
  const exporter::Network net = sample_network();
  const exporter::Network folded = exporter::fold_normalization(net);
  EXPECT_FALSE(folded.input_norm || folded.output_norm);
  for (const auto& x : test::random_inputs(3, 50, 5)) {
    const auto a = exporter::evaluate(net, x), b = exporter::evaluate(folded, x);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5 * std::max(1.0, std::fabs(a[i])));
  }
  exporter::Network tanh_last = net;
  tanh_last.layers.back().act = Activation::Tanh;
  EXPECT_THROW(exporter::fold_normalization(tanh_last), std::invalid_argument);
}

TEST(Metadata, PolicySpecAndRuntimeVersionAreEmbedded) {
  const exporter::Network net = sample_network();
  const auto bytes = exporter::write_tflite(net);
  EXPECT_EQ(std::string(bytes.begin() + 4, bytes.begin() + 8), "TFL3");
  const auto spec = exporter::read_policy_spec(bytes, "float");
  ASSERT_TRUE(spec);
  EXPECT_EQ(*spec, *net.policy);
  EXPECT_EQ(spec->thrust_max_n, 8);
  EXPECT_EQ(spec->rate_hz, 100);
  EXPECT_EQ(exporter::read_metadata_text(bytes, "min_runtime_version").value_or(""), "1.14.0");  // TANH

  const auto q = exporter::quantize(net, test::random_inputs(3, 100, 3));
  const auto qbytes = exporter::write_tflite(q);
  EXPECT_EQ(*exporter::read_policy_spec(qbytes, "int8"), *net.policy);

  exporter::Network plain = net;
  plain.policy.reset();
  plain.layers[1].act = Activation::Relu;
  const auto pbytes = exporter::write_tflite(plain);
  EXPECT_FALSE(exporter::read_policy_spec(pbytes));
  EXPECT_EQ(exporter::read_metadata_text(pbytes, "min_runtime_version").value_or(""), "1.5.0");
}

TEST(Metadata, ReadsTheConverterWrittenEntriesOfThePx4Policy) {
  const auto bytes = exporter::read_file(std::string(NNFC_TESTDATA) + "/tflite/px4_x500_e2e_15088.tflite");
  EXPECT_EQ(exporter::read_metadata_text(bytes, "min_runtime_version").value_or(""), "2.0.0");
  EXPECT_FALSE(exporter::read_policy_spec(bytes));
  const auto md = exporter::read_metadata(bytes);
  ASSERT_EQ(md.size(), 2u);
  EXPECT_EQ(md[1].name, "CONVERSION_METADATA");
}

TEST(PolicySpec, JsonRoundTripAndErrors) {
  const exporter::PolicySpec s = exporter::x500_policy_spec();
  EXPECT_EQ(s.observation.size(), 15u);
  EXPECT_EQ(s.action.size(), 4u);
  EXPECT_EQ(exporter::parse_policy_spec(exporter::to_json(s), "x"), s);
  auto err = [](const std::string& j) {
    try {
      exporter::parse_policy_spec(j, "spec.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(err("{\"rate_hz\": 100, \"observation\": [], \"action\": []}").find("spec.json: missing key 'thrust'"),
            std::string::npos);
  EXPECT_NE(err("{\"nnfc_policy\": 2}").find("version 2 is not supported"), std::string::npos);
  EXPECT_NE(err("{\"rate_hz\": 100, \"observation\": [{\"name\": \"a\", \"min\": 1}]}")
                .find("observation[0]: missing key 'max'"),
            std::string::npos);
  EXPECT_NE(err("[1, 2").find("not valid JSON"), std::string::npos);
  // The lean it was trained with: written only when there is one, read back, never negative.
  EXPECT_EQ(exporter::to_json(s).find("extf_k"), std::string::npos);
  exporter::PolicySpec lean = s;
  lean.extf_k = 10;
  EXPECT_NE(exporter::to_json(lean).find("\"extf_k\":10"), std::string::npos) << exporter::to_json(lean);
  EXPECT_EQ(exporter::parse_policy_spec(exporter::to_json(lean), "x"), lean);
  std::string neg = exporter::to_json(lean);
  neg.replace(neg.find("\"extf_k\":10"), 12, "\"extf_k\":-1");
  EXPECT_NE(err(neg).find("spec.json.extf_k: must be >= 0"), std::string::npos) << err(neg);
  // And the tilt into it, the same way.
  EXPECT_EQ(exporter::to_json(s).find("extf_tilt"), std::string::npos);
  exporter::PolicySpec tilt = s;
  tilt.extf_tilt = 0.75;
  EXPECT_NE(exporter::to_json(tilt).find("\"extf_tilt\":0.75"), std::string::npos) << exporter::to_json(tilt);
  EXPECT_EQ(exporter::parse_policy_spec(exporter::to_json(tilt), "x"), tilt);
  neg = exporter::to_json(tilt);
  neg.replace(neg.find("\"extf_tilt\":0.75"), 16, "\"extf_tilt\":-1");
  EXPECT_NE(err(neg).find("spec.json.extf_tilt: must be >= 0"), std::string::npos) << err(neg);
}

// The spec's text (nlohmann-json) gives back every double and string exactly: numbers that are no short
// decimal, a float widened to double, escapes.
TEST(PolicySpec, JsonNumbersAndStringsRoundTripExactly) {
  exporter::PolicySpec s = exporter::x500_policy_spec();
  s.rate_hz = 650.0 / 3.0;
  s.observation[0].min = -0.1;
  s.observation[0].max = 1e-7;
  s.observation[1].max = static_cast<double>(0.1f);
  s.thrust_min_n = 0.30000000000000004;
  s.thrust_max_n = 8.000000000000002;
  s.frames = "quote \" backslash \\ tab \t newline \n";
  s.action[0].name = "m\"1";
  const std::string json = exporter::to_json(s);
  EXPECT_EQ(exporter::parse_policy_spec(json, "x"), s) << json;
  exporter::PolicySpec bad = s;
  bad.thrust_max_n = NAN;
  EXPECT_THROW(exporter::to_json(bad), std::invalid_argument);
}

TEST(Reader, RejectsBadFilesWithAMessage) {
  auto bytes = exporter::write_tflite(sample_network());
  auto msg = [](std::vector<uint8_t> b) {
    try {
      exporter::read_metadata(b, "m.tflite");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto wrong_id = bytes;
  wrong_id[4] = 'X';
  EXPECT_NE(msg(wrong_id).find("m.tflite: file identifier is not \"TFL3\""), std::string::npos);
  EXPECT_NE(msg({1, 2, 3}).find("too short"), std::string::npos);
  // Every truncation is rejected (never read out of bounds: this also runs under ASan).
  for (size_t n = 8; n < bytes.size(); n += 7)
    EXPECT_NE(msg(std::vector<uint8_t>(bytes.begin(), bytes.begin() + n)), "(no error)") << n;
  EXPECT_EQ(msg(bytes), "(no error)");
}

TEST(Reader, ReadsBackWhatTheWriterWrote) {
  const exporter::Network net = sample_network();
  const exporter::Network back = exporter::network_from_tflite(exporter::write_tflite(net));
  expect_same_network(exporter::fold_normalization(net), back);
  EXPECT_EQ(*back.policy, *net.policy);
  const auto q = exporter::quantize(net, test::random_inputs(3, 10, 1));
  EXPECT_THROW(exporter::network_from_tflite(exporter::write_tflite(q, {.int8_io = true})), std::invalid_argument);
}

TEST(Quantize, FixedPointHelpersMatchTflite) {
  int32_t m;
  int shift;
  exporter::quantize_multiplier(0.5, &m, &shift);
  EXPECT_EQ(m, 1 << 30);
  EXPECT_EQ(shift, 0);
  exporter::quantize_multiplier(0.75, &m, &shift);
  EXPECT_EQ(m, 1610612736);
  EXPECT_EQ(shift, 0);
  exporter::quantize_multiplier(3.0, &m, &shift);
  EXPECT_EQ(m, 1610612736);
  EXPECT_EQ(shift, 2);
  // gemmlowp's doubling high multiply rounds ties up: 6 * 0.75 = 4.5 -> 5, -6 * 0.75 = -4.5 -> -4;
  // its rounding right shift rounds ties away from zero: 1.5 -> 2, -1.5 -> -2.
  exporter::quantize_multiplier(0.75, &m, &shift);
  EXPECT_EQ(exporter::multiply_by_quantized_multiplier(3, m, shift), 2);
  EXPECT_EQ(exporter::multiply_by_quantized_multiplier(6, m, shift), 5);
  EXPECT_EQ(exporter::multiply_by_quantized_multiplier(-6, m, shift), -4);
  exporter::quantize_multiplier(1.0 / 1024, &m, &shift);
  EXPECT_EQ(shift, -9);
  EXPECT_EQ(exporter::multiply_by_quantized_multiplier(1536, m, shift), 2);  // 1.5 -> 2
  EXPECT_EQ(exporter::multiply_by_quantized_multiplier(-1536, m, shift), -2);
}

TEST(Quantize, FollowsTflitesScheme) {
  const exporter::Network net = test::random_network(4, {{8, Activation::Relu}, {3, Activation::Tanh}}, 9);
  auto calib = test::random_inputs(4, 300, 2, -1.0f, 3.0f);
  calib.push_back({-1.0f, 3.0f, 0.0f, 0.0f});  // the range's ends, exactly
  const auto q = exporter::quantize(net, calib);
  // Input range [-1, 3]: scale 4/255, zero point round(-128 + 1 / scale) = round(-64.25) = -64.
  EXPECT_NEAR(q.input.scale, 4.0 / 255, 2e-4);
  EXPECT_EQ(q.input.zero_point, -64);
  const auto& l0 = q.layers[0];
  EXPECT_EQ(l0.weight_scales.size(), 8u);
  for (int r = 0; r < 8; ++r) {
    int8_t peak = 0;
    for (int c = 0; c < 4; ++c) peak = std::max<int8_t>(peak, static_cast<int8_t>(std::abs(l0.weights[r * 4 + c])));
    EXPECT_EQ(peak, 127) << "row " << r << ": symmetric scale uses the full range";
  }
  EXPECT_EQ(l0.fc_output.zero_point, -128);  // relu output: range starts at 0
  ASSERT_TRUE(q.layers[1].act_output);
  EXPECT_EQ(q.layers[1].act_output->scale, 1.0f / 128);
  EXPECT_EQ(q.layers[1].act_output->zero_point, 0);
  EXPECT_THROW(exporter::quantize(net, {}), std::invalid_argument);
  EXPECT_THROW(exporter::quantize(net, test::random_inputs(3, 5, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace nnfc

#include "export/from_learn.h"

namespace nnfc {
namespace {

TEST(FromLearn, TakesTheTrainersNetworkAndRefusesElu) {
  learn::DenseNet d;
  d.layers.push_back({2, 3, {1, 2, 3, 4, 5, 6}, {0.1f, 0.2f, 0.3f}, learn::Activation::Relu});
  d.layers.push_back({3, 1, {1, -1, 0.5f}, {0}, learn::Activation::Tanh});
  const exporter::Network n = exporter::from_dense_net(d);
  ASSERT_EQ(n.layers.size(), 2u);
  EXPECT_EQ(n.layers[0].act, Activation::Relu);
  EXPECT_EQ(n.layers[1].act, Activation::Tanh);
  const std::vector<float> x{0.3f, -0.7f};
  const auto want = d(x);  // the trainer's own evaluation (its clip does not bite here)
  EXPECT_NEAR(exporter::evaluate(n, x)[0], want[0], 1e-6);
  d.layers[0].act = learn::Activation::Elu;
  EXPECT_THROW(exporter::from_dense_net(d), std::invalid_argument);
}

}  // namespace
}  // namespace nnfc
