// ModelBase::open's last stage: the static arena plan over the execution steps.
#include "nn/kernels.h"
#include "nn/model_open.h"

namespace nnfc::nn::detail {

namespace {
uint32_t align_up(uint64_t v) { return uint32_t((v + kArenaAlign - 1) / kArenaAlign * kArenaAlign); }
}  // namespace

// Greedy static plan: largest tensors first, each at the lowest 16-aligned offset that does not
// overlap a placed tensor whose lifetime (first write .. last read, in steps) intersects its own.
bool plan_arena(OpenModel& m, Error* e) {
  constexpr int kEnd = 1 << 30;
  int first[kMaxTensors], last[kMaxTensors];
  bool used[kMaxTensors] = {};
  for (size_t t = 0; t < m.s.num_tensors; ++t) {
    first[t] = kEnd;
    last[t] = -1;
  }
  for (size_t j = 0; j < m.s.num_inputs; ++j) {
    int t = m.s.inputs[j];
    used[t] = true;
    first[t] = -1;
  }
  for (size_t k = 0; k < m.s.num_steps; ++k) {
    const Step& s = m.steps[k];
    int16_t ins[3] = {s.a, s.b, s.c};
    for (int16_t t : ins)
      if (t >= 0 && !m.tensors[t].is_constant()) {
        used[t] = true;
        if (int(k) > last[t]) last[t] = int(k);
      }
    used[s.out] = true;
    if (int(k) < first[s.out]) first[s.out] = int(k);
    if (int(k) > last[s.out]) last[s.out] = int(k);
  }
  for (size_t j = 0; j < m.s.num_outputs; ++j) last[m.s.outputs[j]] = kEnd;
  int16_t order[kMaxTensors];
  size_t count = 0;
  uint64_t no_reuse = 0;
  for (size_t t = 0; t < m.s.num_tensors; ++t) {
    m.tensors[t].arena_offset = -1;
    if (used[t] && !m.tensors[t].is_constant()) {
      order[count++] = int16_t(t);
      no_reuse += align_up(m.tensors[t].bytes);
    }
  }
  for (size_t i = 1; i < count; ++i)  // insertion sort: size descending, then index
    for (size_t j = i; j > 0 && m.tensors[order[j]].bytes > m.tensors[order[j - 1]].bytes; --j) {
      int16_t tmp = order[j];
      order[j] = order[j - 1];
      order[j - 1] = tmp;
    }
  uint64_t total = 0;
  for (size_t i = 0; i < count; ++i) {
    int t = order[i];
    uint32_t size = align_up(m.tensors[t].bytes);
    uint64_t best = 0;
    for (bool moved = true; moved;) {  // bump past every conflicting placed tensor until none overlaps
      moved = false;
      for (size_t j = 0; j < i; ++j) {
        int u = order[j];
        bool live_together = first[t] <= last[u] && first[u] <= last[t];
        uint64_t uo = uint64_t(m.tensors[u].arena_offset), ue = uo + align_up(m.tensors[u].bytes);
        if (live_together && best < ue && uo < best + size) {
          best = ue;
          moved = true;
        }
      }
    }
    if (best + size > kMaxArenaBytes)
      return Msg(e, Status::kTooLarge).s("activations need more than ").u(kMaxArenaBytes).s(" bytes of arena"), false;
    m.tensors[t].arena_offset = int32_t(best);
    if (best + size > total) total = best + size;
  }
  m.s.activation_bytes = uint32_t(total);
  m.s.activation_bytes_no_reuse = uint32_t(no_reuse);
  for (size_t k = 0; k < m.s.num_steps; ++k) {
    Step& s = m.steps[k];
    if (s.kind == StepKind::kLutI8 || s.kind == StepKind::kBinaryI8) {
      s.persistent = uint32_t(total);
      total += s.kind == StepKind::kLutI8 ? 256 : align_up(sizeof(kernels::BinaryInt8Params));
      continue;
    }
    if (s.kind != StepKind::kFcI8) continue;
    s.persistent = uint32_t(total);
    total += align_up(uint64_t(8) * (s.per_channel ? uint32_t(s.out_dim) : 1u));
    if (total > kMaxArenaBytes)
      return Msg(e, Status::kTooLarge).s("arena would exceed ").u(kMaxArenaBytes).s(" bytes"), false;
  }
  m.s.arena_bytes = uint32_t(total);
  return true;
}

}  // namespace nnfc::nn::detail
