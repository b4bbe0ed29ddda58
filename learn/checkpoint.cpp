#include "learn/checkpoint.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace nnfc::learn {

namespace {
constexpr char kMagic[8] = {'N', 'N', 'F', 'C', 'P', 'P', 'O', '1'};

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), f_(path, std::ios::binary) {
    if (!f_) throw std::runtime_error(path + ": cannot open for writing");
  }
  void raw(const void* p, std::size_t n) { f_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n)); }
  void i64(std::int64_t v) { raw(&v, 8); }
  void f32(float v) { raw(&v, 4); }
  void floats(const std::vector<float>& v) {
    i64(static_cast<std::int64_t>(v.size()));
    raw(v.data(), v.size() * 4);
  }
  void doubles(const std::vector<double>& v) {
    i64(static_cast<std::int64_t>(v.size()));
    raw(v.data(), v.size() * 8);
  }
  void mlp(const Mlp& m) {
    i64(static_cast<std::int64_t>(m.sizes().size()));
    for (int s : m.sizes()) i64(s);
    i64(static_cast<int>(m.hidden_activation()));
    i64(static_cast<int>(m.output_activation()));
    floats(m.params());
  }
  void stats(const RunningStats& s) {
    doubles(s.raw_mean());
    doubles(s.raw_var());
    const double c = s.raw_count();
    raw(&c, 8);
  }
  void finish() {
    f_.flush();
    if (!f_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream f_;
};

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), f_(path, std::ios::binary) {
    if (!f_) throw std::runtime_error(path + ": cannot open checkpoint");
  }
  void raw(void* p, std::size_t n) {
    f_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (!f_) fail("truncated file");
  }
  std::int64_t i64() {
    std::int64_t v;
    raw(&v, 8);
    return v;
  }
  float f32() {
    float v;
    raw(&v, 4);
    return v;
  }
  std::int64_t count(std::int64_t max) {
    const std::int64_t n = i64();
    if (n < 0 || n > max) fail("implausible array length " + std::to_string(n));
    return n;
  }
  std::vector<float> floats() {
    std::vector<float> v(static_cast<std::size_t>(count(1 << 26)));
    raw(v.data(), v.size() * 4);
    return v;
  }
  std::vector<double> doubles() {
    std::vector<double> v(static_cast<std::size_t>(count(1 << 20)));
    raw(v.data(), v.size() * 8);
    return v;
  }
  Activation act() {
    const auto a = i64();
    if (a < 0 || a > 3) fail("unknown activation " + std::to_string(a));
    return static_cast<Activation>(a);
  }
  Mlp mlp() {
    std::vector<int> sizes(static_cast<std::size_t>(count(64)));
    for (int& s : sizes) {
      const auto v = i64();
      if (v <= 0 || v > 65536) fail("bad layer size " + std::to_string(v));
      s = static_cast<int>(v);
    }
    if (sizes.size() < 2) fail("network with fewer than two layer sizes");
    const Activation h = act(), o = act();
    Mlp m(sizes, h, o);
    auto p = floats();
    if (p.size() != m.num_params()) fail("parameter count does not match the layer sizes");
    m.params() = std::move(p);
    return m;
  }
  RunningStats stats(int dim) {
    RunningStats s(dim);
    s.raw_mean() = doubles();
    s.raw_var() = doubles();
    raw(&s.raw_count(), 8);
    if (static_cast<int>(s.raw_mean().size()) != dim || static_cast<int>(s.raw_var().size()) != dim)
      fail("statistics dimension does not match the network");
    return s;
  }
  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(path_ + ": bad checkpoint: " + what); }

 private:
  std::string path_;
  std::ifstream f_;
};

TrainerState read(const std::string& path, bool policy_only) {
  Reader r(path);
  char magic[8];
  r.raw(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) r.fail("not an nnfc PPO checkpoint (magic)");
  TrainerState s;
  s.actor = r.mlp();
  s.log_std = r.floats();
  if (static_cast<int>(s.log_std.size()) != s.actor.output_size()) r.fail("log_std size differs from action size");
  s.normalize_obs = r.i64() != 0;
  s.obs_stats = r.stats(s.actor.input_size());
  if (policy_only) return s;
  s.critic = r.mlp();
  s.value_stats = r.stats(1);
  s.actor_m = r.floats();
  s.actor_v = r.floats();
  s.critic_m = r.floats();
  s.critic_v = r.floats();
  s.adam_steps = r.i64();
  s.lr = r.f32();
  s.iteration = r.i64();
  s.env_steps = r.i64();
  return s;
}
}  // namespace

void save_checkpoint(const std::string& path, const TrainerState& s) {
  Writer w(path);
  w.raw(kMagic, 8);
  w.mlp(s.actor);
  w.floats(s.log_std);
  w.i64(s.normalize_obs ? 1 : 0);
  w.stats(s.obs_stats);
  w.mlp(s.critic);
  w.stats(s.value_stats);
  w.floats(s.actor_m);
  w.floats(s.actor_v);
  w.floats(s.critic_m);
  w.floats(s.critic_v);
  w.i64(s.adam_steps);
  w.f32(s.lr);
  w.i64(s.iteration);
  w.i64(s.env_steps);
  w.finish();
}

TrainerState load_checkpoint(const std::string& path) { return read(path, false); }

DenseNet fold_observation_normalization(const Mlp& actor, const RunningStats& obs, bool normalize) {
  DenseNet net = actor.to_dense(true);
  if (!normalize) return net;
  // W (x - m) / s + b = (W / s) x + (b - (W / s) m), per input column, accumulated in double.
  DenseLayer& l0 = net.layers.front();
  for (int o = 0; o < l0.out; ++o) {
    double shift = 0;
    for (int i = 0; i < l0.in; ++i) {
      float& w = l0.weight[static_cast<std::size_t>(o) * l0.in + i];
      w = w * obs.inv_std(i);
      shift += static_cast<double>(w) * obs.mean(i);
    }
    l0.bias[o] = static_cast<float>(l0.bias[o] - shift);
  }
  return net;
}

DenseNet load_policy(const std::string& path) {
  TrainerState s = read(path, true);
  return fold_observation_normalization(s.actor, s.obs_stats, s.normalize_obs);
}

}  // namespace nnfc::learn
