#include "sim/batch.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim/detail/kernel_dispatch.h"
#include "sim/motor_model.h"
#include "sim/random.h"

namespace nnfc::sim {
namespace {

// Persistent workers for step(): part p of `parts` runs on worker p (the caller takes part 0).
class WorkerPool {
 public:
  explicit WorkerPool(int threads) : threads_(std::max(1, threads)) {
    for (int i = 1; i < threads_; ++i) workers_.emplace_back([this, i] { loop(i); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
      ++generation_;
    }
    start_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return threads_; }
  void run(const std::function<void(int)>& fn) {
    if (threads_ == 1) return fn(0);
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = &fn;
      pending_ = threads_ - 1;
      ++generation_;
    }
    start_.notify_all();
    fn(0);
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void loop(int index) {
    uint64_t seen = 0;
    for (;;) {
      const std::function<void(int)>* job;
      {
        std::unique_lock<std::mutex> lock(mu_);
        start_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop_) return;
        job = job_;
      }
      (*job)(index);
      {
        std::lock_guard<std::mutex> lock(mu_);
        --pending_;
      }
      done_.notify_one();
    }
  }
  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int pending_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

void check_index(int i, int n, const char* what) {
  if (i < 0 || i >= n)
    throw std::out_of_range(std::string("sim::Batch: ") + what + " index " + std::to_string(i) + " out of range [0, " +
                            std::to_string(n) + ")");
}

}  // namespace

template <typename T>
struct BatchT<T>::Impl {
  using V = std::vector<T>;
  V state[detail::kStateSize];
  V rotor[kMaxMotors], rotor_cmd[kMaxMotors], cmd[kMaxMotors], k_thrust[kMaxMotors];
  V lag_up_half[kMaxMotors], lag_up_full[kMaxMotors], lag_down_half[kMaxMotors], lag_down_full[kMaxMotors];
  V inv_mass, inertia[6], inv_inertia[6];
  V user_force[3], user_torque[3];    // set_external_wrench
  V total_force[3], total_torque[3];  // user + disturbance, what the kernel reads
  double dist_phi = 0, dist_force_sigma = 0, dist_torque_sigma = 0;
  std::vector<Eigen::Matrix<double, 6, 1>> dist;  // per vehicle: force world xyz, torque body xyz
  bool disturb = false;
  // The Gauss-Markov step sizes (and whether there are gusts at all) from the config's stds and dist_phi.
  void set_disturbance(const DisturbanceConfig& dc, bool enabled) {
    disturb = enabled && (dc.force_std > 0 || dc.torque_std > 0);
    dist_force_sigma = dc.force_std * std::sqrt(1 - dist_phi * dist_phi);
    dist_torque_sigma = dc.torque_std * std::sqrt(1 - dist_phi * dist_phi);
  }
  V accel[3], on_ground, touchdown, crashed;
  std::vector<ParamScales> scales;
  std::vector<Rng> rng;
  detail::KernelConstants<T> kc{};
  detail::StepBlockFn<T> kernel = nullptr;
  std::unique_ptr<WorkerPool> pool;

  detail::KernelLanes<T> lanes(int first, int m) {
    detail::KernelLanes<T> L{};
    for (int a = 0; a < detail::kStateSize; ++a) L.state[a] = state[a].data() + first;
    for (int j = 0; j < m; ++j) {
      L.rotor[j] = rotor[j].data() + first;
      L.rotor_cmd[j] = rotor_cmd[j].data() + first;
      L.k_thrust[j] = k_thrust[j].data() + first;
      L.lag_up_half[j] = lag_up_half[j].data() + first;
      L.lag_up_full[j] = lag_up_full[j].data() + first;
      L.lag_down_half[j] = lag_down_half[j].data() + first;
      L.lag_down_full[j] = lag_down_full[j].data() + first;
    }
    L.inv_mass = inv_mass.data() + first;
    for (int a = 0; a < 6; ++a) {
      L.inertia[a] = inertia[a].data() + first;
      L.inv_inertia[a] = inv_inertia[a].data() + first;
    }
    for (int a = 0; a < 3; ++a) {
      L.force_ext[a] = (disturb ? total_force[a] : user_force[a]).data() + first;
      L.torque_ext[a] = (disturb ? total_torque[a] : user_torque[a]).data() + first;
      L.accel[a] = accel[a].data() + first;
    }
    L.on_ground = on_ground.data() + first;
    L.touchdown = touchdown.data() + first;
    L.crashed = crashed.data() + first;
    return L;
  }
};

template <typename T>
BatchT<T>::BatchT(const RobotConfig& robot, int n, const SimOptions& options, int threads, uint64_t first_stream)
    : robot_(robot),
      options_(options),
      n_(n),
      m_(static_cast<int>(robot.motors.size())),
      impl_(std::make_unique<Impl>()) {
  validate_robot_config(robot_);
  if (n < 1) throw std::invalid_argument("sim::Batch: need at least one vehicle");
  if (!(options.dt > 0) || !std::isfinite(options.dt)) throw std::invalid_argument("sim::Batch: dt must be > 0");
  padded_ = (n + kBlock - 1) / kBlock * kBlock;
  static_assert(kBlock == detail::kKernelBlock && kMaxMotors == detail::kMaxMotors);
  Impl& d = *impl_;
  auto alloc = [&](std::vector<T>& v, T value) { v.assign(static_cast<size_t>(padded_), value); };
  for (auto& v : d.state) alloc(v, T(0));
  alloc(d.state[6], T(1));               // qw
  km_ = detail::kernel_motor_count(m_);  // extra motors: k = 0, never thrust
  for (int j = 0; j < km_; ++j) {
    for (auto* v : {&d.rotor[j], &d.rotor_cmd[j], &d.cmd[j], &d.k_thrust[j], &d.lag_up_half[j], &d.lag_up_full[j],
                    &d.lag_down_half[j], &d.lag_down_full[j]})
      alloc(*v, T(0));
  }
  alloc(d.inv_mass, T(0));
  for (int a = 0; a < 6; ++a) {
    alloc(d.inertia[a], T(0));
    alloc(d.inv_inertia[a], T(0));
  }
  for (int a = 0; a < 3; ++a)
    for (auto* v : {&d.user_force[a], &d.user_torque[a], &d.total_force[a], &d.total_torque[a], &d.accel[a]})
      alloc(*v, T(0));
  alloc(d.on_ground, T(0));
  alloc(d.touchdown, T(0));
  alloc(d.crashed, T(0));

  d.dist_phi = std::exp(-options_.dt / robot_.disturbance.correlation_time);
  d.set_disturbance(robot_.disturbance, options_.disturbances);
  d.dist.assign(static_cast<size_t>(padded_), Eigen::Matrix<double, 6, 1>::Zero());
  d.rng.reserve(static_cast<size_t>(padded_));
  for (int i = 0; i < padded_; ++i) d.rng.emplace_back(options_.seed, first_stream + static_cast<uint64_t>(i));

  auto& kc = d.kc;
  for (int j = 0; j < m_; ++j) {
    const MotorConfig& mc = robot_.motors[static_cast<size_t>(j)];
    const Eigen::Vector3d tq = mc.position.cross(mc.axis) - mc.direction * mc.torque_coefficient * mc.axis;
    for (int a = 0; a < 3; ++a) {
      kc.force_coef[j][a] = static_cast<T>(mc.axis[a]);
      kc.torque_coef[j][a] = static_cast<T>(tq[a]);
    }
  }
  for (int a = 0; a < 3; ++a) {
    kc.drag_linear[a] = static_cast<T>(robot_.drag_linear[a]);
    kc.drag_quadratic[a] = static_cast<T>(robot_.drag_quadratic[a]);
    kc.drag_angular[a] = static_cast<T>(robot_.drag_angular[a]);
  }
  kc.gravity = static_cast<T>(options_.gravity);
  kc.dt = static_cast<T>(options_.dt);
  kc.ground = options_.ground;
  kc.ground_z = static_cast<T>(options_.ground_z);
  kc.crash_speed_sq = static_cast<T>(robot_.contact.crash_speed * robot_.contact.crash_speed);
  kc.cos_crash_tilt = static_cast<T>(std::cos(robot_.contact.crash_tilt));
  d.kernel = detail::select_kernel<T>();

  d.scales.assign(static_cast<size_t>(padded_), ParamScales{});
  for (int i = 0; i < padded_; ++i) {
    set_scales(i, ParamScales{});
    reset(i, State{});
  }
  d.pool = std::make_unique<WorkerPool>(
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

template <typename T>
BatchT<T>::~BatchT() = default;

template <typename T>
int BatchT<T>::threads() const {
  return impl_->pool->size();
}

template <typename T>
typename BatchT<T>::State BatchT<T>::state(int i) const {
  check_index(i, padded_, "vehicle");
  const Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  State s;
  for (int a = 0; a < 3; ++a) {
    s.position[a] = d.state[a][u];
    s.velocity[a] = d.state[3 + a][u];
    s.angular_velocity[a] = d.state[10 + a][u];
  }
  s.attitude = Eigen::Quaternion<T>(d.state[6][u], d.state[7][u], d.state[8][u], d.state[9][u]);
  for (int j = 0; j < m_; ++j) s.rotor_speed[static_cast<size_t>(j)] = d.rotor[j][u];
  return s;
}

template <typename T>
void BatchT<T>::set_state(int i, const State& s) {
  check_index(i, padded_, "vehicle");
  if (!(s.attitude.norm() > T(1e-6)) || !s.position.allFinite() || !s.velocity.allFinite() ||
      !s.angular_velocity.allFinite())
    throw std::invalid_argument("sim::Batch::set_state: non-finite state or zero quaternion");
  Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  for (int a = 0; a < 3; ++a) {
    d.state[a][u] = s.position[a];
    d.state[3 + a][u] = s.velocity[a];
    d.state[10 + a][u] = s.angular_velocity[a];
  }
  const Eigen::Quaternion<T> q = s.attitude.normalized();
  d.state[6][u] = q.w();
  d.state[7][u] = q.x();
  d.state[8][u] = q.y();
  d.state[9][u] = q.z();
  for (int j = 0; j < m_; ++j) d.rotor[j][u] = std::max(T(0), s.rotor_speed[static_cast<size_t>(j)]);
}

template <typename T>
void BatchT<T>::reset(int i, const State& s) {
  set_state(i, s);
  Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  const bool resting = options_.ground && static_cast<double>(s.position.z()) >= options_.ground_z;
  d.on_ground[u] = resting ? T(1) : T(0);
  d.touchdown[u] = T(0);
  d.crashed[u] = T(0);
  for (int a = 0; a < 3; ++a) {
    d.accel[a][u] = T(0);
    d.total_force[a][u] = d.user_force[a][u];
    d.total_torque[a][u] = d.user_torque[a][u];
  }
  d.dist[u].setZero();
}

template <typename T>
const T* BatchT<T>::field(Field f) const {
  return impl_->state[static_cast<int>(f)].data();
}
template <typename T>
const T* BatchT<T>::rotor_speed(int motor) const {
  return impl_->rotor[motor].data();
}
template <typename T>
uint8_t BatchT<T>::flags(int i) const {
  check_index(i, n_, "vehicle");
  const Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  return static_cast<uint8_t>((d.on_ground[u] > 0 ? kOnGround : 0) | (d.touchdown[u] > 0 ? kTouchdown : 0) |
                              (d.crashed[u] > 0 ? kCrashed : 0));
}
template <typename T>
typename BatchT<T>::Vec3 BatchT<T>::acceleration(int i) const {
  const auto u = static_cast<size_t>(i);
  return {impl_->accel[0][u], impl_->accel[1][u], impl_->accel[2][u]};
}
template <typename T>
typename BatchT<T>::Vec3 BatchT<T>::specific_force_body(int i) const {
  const Vec3 f = acceleration(i) - Vec3(0, 0, static_cast<T>(options_.gravity));
  return state(i).attitude.conjugate() * f;
}

template <typename T>
void BatchT<T>::set_scales(int i, const ParamScales& s) {
  check_index(i, padded_, "vehicle");
  Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  if (!(s.mass > 0 && s.thrust_coefficient > 0 && s.motor_time_constant > 0 && (s.inertia.array() > 0).all()))
    throw std::invalid_argument("sim::Batch::set_scales: scales must be > 0");
  d.scales[u] = s;
  d.inv_mass[u] = static_cast<T>(1.0 / (robot_.mass * s.mass));
  Eigen::Matrix3d I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = robot_.inertia(r, c) * std::sqrt(s.inertia[r] * s.inertia[c]);
  const Eigen::Matrix3d J = I.inverse();
  const int idx[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (int a = 0; a < 6; ++a) {
    d.inertia[a][u] = static_cast<T>(I(idx[a][0], idx[a][1]));
    // symmetric by construction; average to keep it exactly symmetric after rounding
    d.inv_inertia[a][u] = static_cast<T>(0.5 * (J(idx[a][0], idx[a][1]) + J(idx[a][1], idx[a][0])));
  }
  const double dt = options_.dt;
  for (int j = 0; j < m_; ++j) {
    const MotorConfig& mc = robot_.motors[static_cast<size_t>(j)];
    d.k_thrust[j][u] = static_cast<T>(thrust_coefficient(mc) * s.thrust_coefficient);
    const double up = mc.time_constant_up * s.motor_time_constant, down = mc.time_constant_down * s.motor_time_constant;
    d.lag_up_half[j][u] = static_cast<T>(-std::expm1(-0.5 * dt / up));
    d.lag_up_full[j][u] = static_cast<T>(-std::expm1(-dt / up));
    d.lag_down_half[j][u] = static_cast<T>(-std::expm1(-0.5 * dt / down));
    d.lag_down_full[j][u] = static_cast<T>(-std::expm1(-dt / down));
  }
}
template <typename T>
ParamScales BatchT<T>::scales(int i) const {
  return impl_->scales[static_cast<size_t>(i)];
}
template <typename T>
void BatchT<T>::randomize_scales(const ScaleRanges& ranges, uint64_t seed) {
  for (int i = 0; i < n_; ++i) set_scales(i, sample_scales(ranges, seed, static_cast<uint64_t>(i)));
}

template <typename T>
void BatchT<T>::set_command(int i, int motor, T command) {
  check_index(i, n_, "vehicle");
  check_index(motor, m_, "motor");
  Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  const MotorConfig& mc = robot_.motors[static_cast<size_t>(motor)];
  const double c = std::isnan(static_cast<double>(command)) ? 0.0 : std::clamp(static_cast<double>(command), 0.0, 1.0);
  d.cmd[motor][u] = static_cast<T>(c);
  d.rotor_cmd[motor][u] =
      static_cast<T>(mc.max_rotor_speed * std::sqrt(core::command_to_thrust_fraction(c, mc.thrust_curve_factor)));
}
template <typename T>
void BatchT<T>::set_commands(std::span<const T> row_major) {
  if (row_major.size() != static_cast<size_t>(n_) * static_cast<size_t>(m_))
    throw std::invalid_argument("sim::Batch::set_commands: expected size() x motor_count() values");
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < m_; ++j) set_command(i, j, row_major[static_cast<size_t>(i * m_ + j)]);
}
template <typename T>
void BatchT<T>::set_thrust(int i, int motor, T newtons) {
  check_index(motor, m_, "motor");
  const double f = std::isnan(static_cast<double>(newtons)) ? 0.0 : static_cast<double>(newtons);
  set_command(i, motor, static_cast<T>(thrust_to_command(robot_.motors[static_cast<size_t>(motor)], f)));
}
template <typename T>
void BatchT<T>::set_thrusts(std::span<const T> row_major) {
  if (row_major.size() != static_cast<size_t>(n_) * static_cast<size_t>(m_))
    throw std::invalid_argument("sim::Batch::set_thrusts: expected size() x motor_count() values");
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < m_; ++j) set_thrust(i, j, row_major[static_cast<size_t>(i * m_ + j)]);
}
template <typename T>
T BatchT<T>::command(int i, int motor) const {
  check_index(i, n_, "vehicle");
  check_index(motor, m_, "motor");
  return impl_->cmd[motor][static_cast<size_t>(i)];
}
template <typename T>
void BatchT<T>::set_external_wrench(int i, const Vec3& force_world, const Vec3& torque_body) {
  check_index(i, n_, "vehicle");
  Impl& d = *impl_;
  const auto u = static_cast<size_t>(i);
  for (int a = 0; a < 3; ++a) {
    d.user_force[a][u] = force_world[a];
    d.user_torque[a][u] = torque_body[a];
  }
}

template <typename T>
void BatchT<T>::set_force_disturbance_std(double std) {
  robot_.disturbance.force_std = std;
  impl_->set_disturbance(robot_.disturbance, options_.disturbances);
}

template <typename T>
void BatchT<T>::step_blocks(int first_block, int last_block) {
  if (first_block < 0 || last_block > block_count() || first_block > last_block)
    throw std::out_of_range("sim::Batch::step_blocks: bad block range");
  Impl& d = *impl_;
  for (int b = first_block; b < last_block; ++b) {
    const int first = b * kBlock;
    if (d.disturb) {  // Gauss-Markov update of each vehicle's disturbance, held over the step
      for (int i = first; i < first + kBlock; ++i) {
        const auto u = static_cast<size_t>(i);
        auto& w = d.dist[u];
        Rng& r = d.rng[u];
        for (int a = 0; a < 6; ++a)
          w[a] = d.dist_phi * w[a] + (a < 3 ? d.dist_force_sigma : d.dist_torque_sigma) * r.normal();
        for (int a = 0; a < 3; ++a) {
          d.total_force[a][u] = d.user_force[a][u] + static_cast<T>(w[a]);
          d.total_torque[a][u] = d.user_torque[a][u] + static_cast<T>(w[3 + a]);
        }
      }
    }
    d.kernel(d.kc, d.lanes(first, km_), km_, options_.integrator == Integrator::kRk4);
  }
}

template <typename T>
void BatchT<T>::step() {
  const int blocks = block_count();
  const int parts = std::min(impl_->pool->size(), blocks);
  if (parts <= 1) {
    step_blocks(0, blocks);
  } else {
    impl_->pool->run([&](int p) {
      if (p >= parts) return;
      step_blocks(blocks * p / parts, blocks * (p + 1) / parts);
    });
  }
  ++steps_;
}

template class BatchT<float>;
template class BatchT<double>;

const char* step_kernel_name() { return detail::kernel_name(); }

ParamScales sample_scales(const ScaleRanges& r, uint64_t seed, uint64_t index) {
  Rng rng(seed ^ 0x5CA1E5ull, index);
  auto draw = [&](double x) { return rng.uniform(1.0 - x, 1.0 + x); };
  ParamScales s;
  s.mass = draw(r.mass);
  for (int a = 0; a < 3; ++a) s.inertia[a] = draw(r.inertia);
  s.thrust_coefficient = draw(r.thrust_coefficient);
  s.motor_time_constant = draw(r.motor_time_constant);
  return s;
}

}  // namespace nnfc::sim
