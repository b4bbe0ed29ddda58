#include "modules/neural_control/policy_model.h"

#include <math.h>
#include <string.h>

#include "core/text_builder.h"
#include "modules/neural_control/observation.h"

namespace nnfc::neural_control {

namespace {

const char* fail(core::TextBuilder& t, const char* what, size_t index, const char* problem, long value, long want) {
  t.put(what);
  t.put(" ");
  t.put_uint(index);
  t.put(": ");
  t.put(problem);
  t.put(" ");
  t.put_int(value);
  t.put(", the policy needs ");
  t.put_int(want);
  return problem;
}

// A tensor fits when it is float32 with `want` elements and every dimension but the last is 1.
const char* check_tensor(core::TextBuilder& t, const char* what, const nn::TensorInfo& ti, long want) {
  if (ti.type != nn::TensorType::kFloat32) {
    t.put(what);
    t.put(" is not float32 (quantized policies need float input and output)");
    return "tensor is not float32";
  }
  if (static_cast<long>(ti.num_elements) != want) return fail(t, what, 0, "has elements", ti.num_elements, want);
  for (int d = 0; d + 1 < ti.rank; ++d)
    if (ti.dims[d] != 1) return fail(t, what, 0, "has a batch dimension of", ti.dims[d], 1);
  return nullptr;
}

}  // namespace

bool json_number(const char* json, size_t size, const char* key, float* out) {
  const size_t klen = strlen(key);
  for (size_t i = 0; i + klen + 2 <= size; ++i) {
    if (json[i] != '"' || memcmp(json + i + 1, key, klen) != 0 || json[i + 1 + klen] != '"') continue;
    size_t j = i + klen + 2;
    // Whitespace, the colon, whitespace: one pass that takes a single ':' (no second one).
    bool colon = false;
    for (; j < size; ++j) {
      const char c = json[j];
      if (c == ':' && !colon)
        colon = true;
      else if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
        break;
    }
    if (!colon) return false;
    double sign = 1, v = 0;
    if (j < size && (json[j] == '-' || json[j] == '+')) sign = json[j++] == '-' ? -1 : 1;
    bool digits = false;
    while (j < size && json[j] >= '0' && json[j] <= '9') v = v * 10 + (json[j++] - '0'), digits = true;
    if (j < size && json[j] == '.') {
      double scale = 0.1;
      for (++j; j < size && json[j] >= '0' && json[j] <= '9'; ++j, scale *= 0.1)
        v += (json[j] - '0') * scale, digits = true;
    }
    if (!digits) return false;
    if (j < size && (json[j] == 'e' || json[j] == 'E')) {
      ++j;
      int esign = 1, e = 0;
      if (j < size && (json[j] == '-' || json[j] == '+')) esign = json[j++] == '-' ? -1 : 1;
      bool edigits = false;
      while (j < size && json[j] >= '0' && json[j] <= '9' && e < 400) e = e * 10 + (json[j++] - '0'), edigits = true;
      if (!edigits) return false;
      for (int k = 0; k < e; ++k) v = esign > 0 ? v * 10.0 : v / 10.0;
    }
    *out = static_cast<float>(sign * v);
    return isfinite(*out);
  }
  return false;
}

const char* check_policy_model(const nn::ModelBase& model, PolicyInfo* info, char* detail, size_t detail_size) {
  core::TextBuilder t{detail, detail_size};
  if (!model.ok()) {
    t.put("model not opened");
    return "model not opened";
  }
  if (model.num_inputs() != 1 || model.num_outputs() != 1) {
    t.put("model has ");
    t.put_uint(model.num_inputs());
    t.put(" inputs and ");
    t.put_uint(model.num_outputs());
    t.put(" outputs, the policy needs 1 and 1");
    return "model needs exactly one input and one output";
  }
  if (const char* why = check_tensor(t, "input", model.input(0), kObservationSize)) return why;
  if (const char* why = check_tensor(t, "output", model.output(0), kActionSize)) return why;

  PolicyInfo p;
  for (size_t i = 0; i < model.num_metadata(); ++i) {
    nn::MetadataInfo m = model.metadata(i);
    if (strcmp(m.name, kPolicyMetadataName) != 0) continue;
    const char* json = reinterpret_cast<const char*>(m.data);
    float lo = 0, hi = 0;
    if (!json_number(json, m.size, "t_min_n", &lo) || !json_number(json, m.size, "t_max_n", &hi)) {
      t.put("metadata nnfc_policy: thrust.t_min_n or thrust.t_max_n missing or not a number");
      return "metadata nnfc_policy: thrust range missing";
    }
    if (!(lo >= 0.f && hi > lo)) {
      t.put("metadata nnfc_policy: thrust range must satisfy 0 <= t_min_n < t_max_n");
      return "metadata nnfc_policy: bad thrust range";
    }
    p.thrust = ThrustSpec{lo, hi};
    p.spec_from_metadata = true;
    float rate = 0;
    if (json_number(json, m.size, "rate_hz", &rate) && rate > 0) p.rate_hz = rate;
    if (json_number(json, m.size, "extf_k", &rate) && rate > 0) p.extf_k = rate;
    if (json_number(json, m.size, "extf_tilt", &rate) && rate > 0) p.extf_tilt = rate;
    break;
  }
  if (info) *info = p;
  return nullptr;
}

}  // namespace nnfc::neural_control
