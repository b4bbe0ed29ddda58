#include "sysid/identify.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/thrust_curve.h"
#include "sim/motor_model.h"
#include "sim/state.h"
#include "sysid/filter.h"

namespace nnfc::sysid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The linear fits, one per equation (sysid/README.md):
//   Z:      -m a_z - quadratic drag      = T_max * sum_j(-axis_jz s_j) + c_z v_bz
//   roll:   dw_x/dt - gyroscopic term    = (T_max / I_xx) * sum_j (p_j x axis_j)_x s_j + b
//   pitch:  likewise about y
//   yaw:    dw_z/dt                      = (c_q T_max / I_zz) * sum_j dir_j (-axis_jz) s_j + b
//   drag x: m a_x + quadratic drag       = -c_x v_bx + b   (and y)
// s_j = (w_j / w_max)^2, the thrust fraction of motor j after the first-order rotor lag.
enum Channel { kZ, kRoll, kPitch, kYaw, kDragX, kDragY, kChannels };
constexpr int kMotorChannels = 4;  // the first four depend on the motor model
constexpr int kMaxCols = 2;

// Sufficient statistics of one channel over one block: X^T X, X^T y, y^T y.
struct Stat {
  double xx[kMaxCols][kMaxCols] = {};
  double xy[kMaxCols] = {};
  double yy = 0;
  double n = 0;
  void add(const double* x, int p, double y) {
    for (int a = 0; a < p; ++a) {
      for (int b = 0; b < p; ++b) xx[a][b] += x[a] * x[b];
      xy[a] += x[a] * y;
    }
    yy += y * y;
    n += 1;
  }
  // Instrumental variables: Z^T X and Z^T y instead (z: the instruments).
  void add_iv(const double* z, const double* x, int p, double y) {
    for (int a = 0; a < p; ++a) {
      for (int b = 0; b < p; ++b) xx[a][b] += z[a] * x[b];
      xy[a] += z[a] * y;
    }
    yy += y * y;
    n += 1;
  }
  void add(const Stat& s, double w) {
    for (int a = 0; a < kMaxCols; ++a) {
      for (int b = 0; b < kMaxCols; ++b) xx[a][b] += w * s.xx[a][b];
      xy[a] += w * s.xy[a];
    }
    yy += w * s.yy;
    n += w * s.n;
  }
};

struct Solution {
  std::array<double, kMaxCols> beta{kNaN, kNaN};
  double ssr = kNaN;
  bool ok = false;
};

Solution solve(const Stat& s, int p) {
  Solution r;
  if (p == 0 || s.n < 10) return r;
  Eigen::MatrixXd A(p, p);
  Eigen::VectorXd b(p);
  for (int a = 0; a < p; ++a) {
    b[a] = s.xy[a];
    for (int c = 0; c < p; ++c) A(a, c) = s.xx[a][c];
  }
  // Relative conditioning: a regressor that never varied (no yaw manoeuvre) leaves the fit singular.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  if (!(es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().maxCoeff())) return r;
  const Eigen::VectorXd beta = A.ldlt().solve(b);
  for (int a = 0; a < p; ++a) r.beta[static_cast<size_t>(a)] = beta[a];
  r.ssr = std::max(0.0, s.yy - beta.dot(b));
  r.ok = std::isfinite(r.ssr);
  return r;
}

Solution solve_iv(const Stat& s, int p) {
  Solution r;
  if (p == 0 || s.n < 10) return r;
  Eigen::MatrixXd A(p, p);
  Eigen::VectorXd b(p);
  for (int a = 0; a < p; ++a) {
    b[a] = s.xy[a];
    for (int c = 0; c < p; ++c) A(a, c) = s.xx[a][c];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto sv = svd.singularValues();
  if (!(sv[p - 1] > 1e-9 * sv[0])) return r;
  const Eigen::VectorXd beta = A.fullPivLu().solve(b);
  for (int a = 0; a < p; ++a) r.beta[static_cast<size_t>(a)] = beta[a];
  r.ok = beta.allFinite();
  return r;
}

// The motor model's free parameters (the fits above are linear given these).
struct Phi {
  double tau_up, tau_down, curve;
};

using BlockStats = std::vector<std::array<Stat, kChannels>>;  // [block][channel]

class Problem {
 public:
  Problem(const FlightData& d, const sim::RobotConfig& base, const SysidOptions& o) : d_(d), mass_(o.mass) {
    n_ = d.size();
    fs_ = 1.0 / d.dt;
    fc_ = o.cutoff_hz > 0 ? o.cutoff_hz : std::min(30.0, 0.15 * fs_);
    m_ = static_cast<int>(base.motors.size());
    for (const auto& mc : base.motors) {
      // Roll/pitch torque per newton (the base c_q's share in x/y is zero for vertical axes).
      const Eigen::Vector3d g = mc.position.cross(mc.axis) - mc.direction * mc.torque_coefficient * mc.axis;
      gx_.push_back(g.x()), gy_.push_back(g.y());
      lift_.push_back(-mc.axis.z());
      yaw_.push_back(mc.direction * -mc.axis.z());
    }
    // Used samples and their blocks: consecutive used samples, cut every block_s (and at gaps).
    const size_t per_block = std::max<size_t>(1, static_cast<size_t>(std::lround(o.block_s * fs_)));
    size_t in_block = 0;
    for (size_t k = 0; k < n_; ++k) {
      if (!d.use[k]) {
        in_block = per_block;  // a gap starts a new block
        continue;
      }
      if (in_block >= per_block) {
        ++blocks_;
        in_block = 0;
      }
      used_.push_back(k);
      block_of_.push_back(blocks_ - 1);
      ++in_block;
    }
    // Targets that do not depend on the motor model.
    std::vector<double> w[3], a[3], v[3];
    for (int i = 0; i < 3; ++i) {
      w[i].resize(n_), a[i].resize(n_), v[i].resize(n_);
      for (size_t k = 0; k < n_; ++k) {
        w[i][k] = d.gyro[k][i];
        a[i][k] = d.accel[k][i];
        v[i][k] = (d.attitude[k].conjugate() * d.velocity[k])[i];  // body frame
      }
    }
    for (int i = 0; i < 3; ++i) {
      wf_[i] = filtfilt_lowpass(w[i], fc_, fs_);
      wd_[i] = derivative(wf_[i], d.dt);
      af_[i] = filtfilt_lowpass(a[i], fc_, fs_);
      // Quadratic drag stays the base's: its force is taken out before the linear fit.
      std::vector<double> q(n_);
      for (size_t k = 0; k < n_; ++k) q[k] = base.drag_quadratic[i] * v[i][k] * std::abs(v[i][k]);
      qf_[i] = filtfilt_lowpass(q, fc_, fs_);
      vf_[i] = filtfilt_lowpass(v[i], fc_, fs_);
    }
    // Gyroscopic coupling with the base's inertia ratios (small in these flights, but known).
    const Eigen::Vector3d I = base.inertia.diagonal();
    std::vector<double> gyr[2];
    for (int i = 0; i < 2; ++i) gyr[i].resize(n_);
    for (size_t k = 0; k < n_; ++k) {
      gyr[0][k] = (I.y() - I.z()) / I.x() * w[1][k] * w[2][k];
      gyr[1][k] = (I.z() - I.x()) / I.y() * w[2][k] * w[0][k];
    }
    for (int i = 0; i < 2; ++i) gyrf_[i] = filtfilt_lowpass(gyr[i], fc_, fs_);
    iv_delay_ = static_cast<size_t>(std::lround(0.05 * fs_));
    has_vel_ = d.has_velocity && d.has_attitude;
    p_[kZ] = d.has_accel ? (has_vel_ ? 2 : 1) : 0;
    p_[kRoll] = p_[kPitch] = p_[kYaw] = 2;
    p_[kDragX] = p_[kDragY] = d.has_accel && has_vel_ ? 2 : 0;
  }

  size_t used() const { return used_.size(); }
  int blocks() const { return blocks_; }
  int cols(int c) const { return p_[c]; }
  double cutoff() const { return fc_; }

  // Block statistics of every channel for the motor model phi.
  BlockStats stats(const Phi& phi) const {
    // Rotor lag over the whole grid (the state at a stretch's start comes from what preceded it).
    std::vector<double> U[4];
    for (auto& u : U) u.assign(n_, 0.0);
    const double up = -std::expm1(-d_.dt / phi.tau_up), down = -std::expm1(-d_.dt / phi.tau_down);
    for (int j = 0; j < m_; ++j) {
      const auto& c = d_.command[static_cast<size_t>(j)];
      double r = std::sqrt(core::command_to_thrust_fraction(c[0], phi.curve));
      for (size_t k = 0; k < n_; ++k) {
        const double s = r * r;
        U[0][k] += lift_[j] * s;
        U[1][k] += gx_[j] * s;
        U[2][k] += gy_[j] * s;
        U[3][k] += yaw_[j] * s;
        const double rc = std::sqrt(core::command_to_thrust_fraction(c[k], phi.curve));
        r += (rc - r) * (rc > r ? up : down);
      }
    }
    for (auto& u : U) u = filtfilt_lowpass(u, fc_, fs_);
    BlockStats st(static_cast<size_t>(blocks_));
    for (size_t i = 0; i < used_.size(); ++i) {
      const size_t k = used_[i];
      auto& b = st[static_cast<size_t>(block_of_[i])];
      if (p_[kZ] > 0) {
        const double x[2] = {U[0][k], vf_[2][k]};
        b[kZ].add(x, p_[kZ], -mass_ * af_[2][k] - qf_[2][k]);
      }
      const double xr[2] = {U[1][k], 1.0}, xp[2] = {U[2][k], 1.0}, xw[2] = {U[3][k], 1.0};
      b[kRoll].add(xr, 2, wd_[0][k] - gyrf_[0][k]);
      b[kPitch].add(xp, 2, wd_[1][k] - gyrf_[1][k]);
      // Yaw moves little in these flights, so the controller's answer to gyro noise is much of what
      // the yaw regressor holds: plain least squares is biased (closed loop). The instrument is the
      // regressor 50 ms earlier, older than the filtered noise at k.
      const double zw[2] = {k >= iv_delay_ ? U[3][k - iv_delay_] : U[3][k], 1.0};
      b[kYaw].add_iv(zw, xw, 2, wd_[2][k]);
      if (p_[kDragX] > 0) {
        const double dx[2] = {-vf_[0][k], 1.0}, dy[2] = {-vf_[1][k], 1.0};
        b[kDragX].add(dx, 2, mass_ * af_[0][k] + qf_[0][k]);
        b[kDragY].add(dy, 2, mass_ * af_[1][k] + qf_[1][k]);
      }
    }
    return st;
  }

  static Stat total(const BlockStats& st, int c, const std::vector<double>& w) {
    Stat s;
    for (size_t b = 0; b < st.size(); ++b)
      if (w[b] != 0) s.add(st[b][static_cast<size_t>(c)], w[b]);
    return s;
  }

  // The motor model's cost: the motor-dependent channels' residuals, each over its noise level.
  double cost(const BlockStats& st, const std::vector<double>& w) const {
    double j = 0;
    for (int c = 0; c < kMotorChannels; ++c) {
      if (sigma2_[c] <= 0 || c == kYaw) continue;
      const Solution s = solve(total(st, c, w), p_[c]);
      if (s.ok) j += s.ssr / sigma2_[c];
    }
    return j;
  }
  void set_noise(const BlockStats& st) {
    const std::vector<double> ones(st.size(), 1.0);
    for (int c = 0; c < kMotorChannels; ++c) {
      const Stat s = total(st, c, ones);
      const Solution r = solve(s, p_[c]);
      sigma2_[c] = r.ok && s.n > 0 ? r.ssr / s.n : 0;
    }
  }

 private:
  const FlightData& d_;
  double mass_;
  size_t n_ = 0;
  double fs_ = 0, fc_ = 0;
  int m_ = 0;
  std::vector<double> gx_, gy_, lift_, yaw_;
  std::vector<size_t> used_;
  std::vector<int> block_of_;
  int blocks_ = 0;
  std::vector<double> wf_[3], wd_[3], af_[3], qf_[3], vf_[3], gyrf_[2];
  bool has_vel_ = false;
  size_t iv_delay_ = 0;
  int p_[kChannels] = {};
  double sigma2_[kMotorChannels] = {};
};

// The physical parameters from one set of fits.
struct Params {
  double tmax = kNaN, cz = kNaN, cx = kNaN, cy = kNaN, ixx = kNaN, iyy = kNaN, izz = kNaN, cq = kNaN, kyaw = kNaN;
  double tau_up = kNaN, tau_down = kNaN, curve = kNaN;
};

Params params_from(const Problem& pb, const BlockStats& st, const std::vector<double>& w, const Phi& phi,
                   const sim::RobotConfig& base, bool roll_pitch_ok) {
  Params p;
  p.tau_up = phi.tau_up, p.tau_down = phi.tau_down, p.curve = phi.curve;
  if (pb.cols(kZ) > 0) {
    const Solution z = solve(Problem::total(st, kZ, w), pb.cols(kZ));
    if (z.ok) {
      p.tmax = z.beta[0];
      if (pb.cols(kZ) > 1) p.cz = z.beta[1];
    }
  }
  const Solution r = solve(Problem::total(st, kRoll, w), 2), q = solve(Problem::total(st, kPitch, w), 2);
  if (r.ok && r.beta[0] > 0) p.ixx = p.tmax / r.beta[0];
  if (q.ok && q.beta[0] > 0) p.iyy = p.tmax / q.beta[0];
  // Yaw sees c_q T_max / I_zz only: I_zz follows the roll/pitch inertia's ratio to the base.
  const Eigen::Vector3d I = base.inertia.diagonal();
  const double scale =
      roll_pitch_ok && std::isfinite(p.ixx) && std::isfinite(p.iyy) ? 0.5 * (p.ixx / I.x() + p.iyy / I.y()) : 1.0;
  p.izz = I.z() * scale;
  const Solution y = solve_iv(Problem::total(st, kYaw, w), 2);
  if (y.ok) {
    p.kyaw = y.beta[0];
    p.cq = y.beta[0] * p.izz / p.tmax;
  }
  if (pb.cols(kDragX) > 0) {
    const Solution dx = solve(Problem::total(st, kDragX, w), 2), dy = solve(Problem::total(st, kDragY, w), 2);
    if (dx.ok) p.cx = dx.beta[0];
    if (dy.ok) p.cy = dy.beta[0];
  }
  return p;
}

// Minimum of a 2-D grid of costs, refined by a quadratic through the 3x3 neighbourhood (grid units).
std::pair<double, double> grid_minimum(const std::vector<double>& cost, int nu, int nd) {
  int best = 0;
  for (int i = 1; i < nu * nd; ++i)
    if (cost[static_cast<size_t>(i)] < cost[static_cast<size_t>(best)]) best = i;
  const int iu = best / nd, id = best % nd;
  if (iu == 0 || id == 0 || iu == nu - 1 || id == nd - 1) return {iu, id};
  Eigen::Matrix<double, 9, 6> A;
  Eigen::Matrix<double, 9, 1> b;
  int r = 0;
  for (int a = -1; a <= 1; ++a)
    for (int c = -1; c <= 1; ++c, ++r) {
      A.row(r) << 1, a, c, a * a, a * c, c * c;
      b[r] = cost[static_cast<size_t>((iu + a) * nd + id + c)];
    }
  const Eigen::Matrix<double, 6, 1> k = A.colPivHouseholderQr().solve(b);
  Eigen::Matrix2d H;
  H << 2 * k[3], k[4], k[4], 2 * k[5];
  if (!(H.determinant() > 0 && H(0, 0) > 0)) return {iu, id};
  const Eigen::Vector2d x = -H.inverse() * Eigen::Vector2d(k[1], k[2]);
  if (std::abs(x[0]) > 1 || std::abs(x[1]) > 1) return {iu, id};
  return {iu + x[0], id + x[1]};
}
double grid_minimum_1d(const std::vector<double>& cost) {
  size_t best = 0;
  for (size_t i = 1; i < cost.size(); ++i)
    if (cost[i] < cost[best]) best = i;
  if (best == 0 || best + 1 == cost.size()) return static_cast<double>(best);
  const double a = cost[best - 1], b = cost[best], c = cost[best + 1];
  const double den = a - 2 * b + c;
  const double x = den > 0 ? 0.5 * (a - c) / den : 0.0;
  return static_cast<double>(best) + std::clamp(x, -1.0, 1.0);
}

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return g;
}
double at_log(const std::vector<double>& g, double x) {  // fractional index into a log-spaced grid
  const double r = std::log(g[1] / g[0]);
  return g[0] * std::exp(r * x);
}

struct Spread {
  double mean = kNaN, std = kNaN;
};
Spread spread(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  Spread s;
  if (f.size() < 2) return s;
  s.mean = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
  double ss = 0;
  for (double x : f) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(f.size() - 1));
  return s;
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

SysidResult identify(const FlightData& d, const sim::RobotConfig& base, const SysidOptions& o) {
  if (!(o.mass > 0) || !std::isfinite(o.mass))
    throw std::invalid_argument("--mass must be > 0 kg (got " + fmt("%g", o.mass) + ")");
  if (base.motors.size() != d.command.size())
    throw std::invalid_argument(d.source + ": the log's motor count differs from the base robot's");
  if (!d.has_accel)
    throw std::runtime_error(d.source +
                             ": no accelerometer data (sensor_accel or sensor_combined): thrust cannot be identified");
  if (d.airborne_s < o.min_airborne_s)
    throw std::runtime_error(
        d.source + ": nothing to identify: " + fmt("%.1f", d.airborne_s) +
        fmt(" s airborne with the motors on (at least %.1f s needed; was the vehicle armed and flying?)",
            o.min_airborne_s));
  SysidResult res;
  res.sources = d.sources;
  res.airborne_s = d.airborne_s;
  const sim::MotorConfig& bm = base.motors.front();
  Problem pb(d, base, o);
  res.cutoff_hz = pb.cutoff();
  res.blocks = pb.blocks();
  const std::vector<double> ones(static_cast<size_t>(pb.blocks()), 1.0);

  const Phi phi0{bm.time_constant_up, bm.time_constant_down, bm.thrust_curve_factor};
  const BlockStats st0 = pb.stats(phi0);
  pb.set_noise(st0);

  // Motor lag: only where the commands are logged fast enough for a lag of tens of ms to show.
  const bool lag_visible = d.command_rate_hz >= 50;
  std::string lag_note;
  // Bootstrap weights: whole blocks drawn with replacement.
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, pb.blocks() - 1);
  std::vector<std::vector<double>> weights(static_cast<size_t>(std::max(0, o.bootstrap)),
                                           std::vector<double>(ones.size(), 0.0));
  for (auto& w : weights)
    for (int i = 0; i < pb.blocks(); ++i) w[static_cast<size_t>(pick(rng))] += 1;

  Phi best = phi0;
  std::vector<Phi> boot_phi(weights.size(), phi0);
  bool tau_ok = false, tau_at_bound = false;
  if (lag_visible) {
    // Coarse log grid 3 ms .. 300 ms for both, then a fine grid around its minimum.
    const auto coarse = log_grid(0.003, 0.3, 15);
    std::vector<double> cc(coarse.size() * coarse.size());
    for (size_t a = 0; a < coarse.size(); ++a)
      for (size_t b = 0; b < coarse.size(); ++b)
        cc[a * coarse.size() + b] = pb.cost(pb.stats({coarse[a], coarse[b], phi0.curve}), ones);
    auto [cu, cd] = grid_minimum(cc, static_cast<int>(coarse.size()), static_cast<int>(coarse.size()));
    const double tu0 = at_log(coarse, cu), td0 = at_log(coarse, cd);
    tau_at_bound = cu <= 0.5 || cd <= 0.5 || cu >= coarse.size() - 1.5 || cd >= coarse.size() - 1.5;
    const int nf = 13;
    const auto fu = log_grid(tu0 / 1.45, tu0 * 1.45, nf), fd = log_grid(td0 / 1.45, td0 * 1.45, nf);
    std::vector<BlockStats> fine(static_cast<size_t>(nf * nf));
    for (int a = 0; a < nf; ++a)
      for (int b = 0; b < nf; ++b)
        fine[static_cast<size_t>(a * nf + b)] =
            pb.stats({fu[static_cast<size_t>(a)], fd[static_cast<size_t>(b)], phi0.curve});
    auto minimum = [&](const std::vector<double>& w) {
      std::vector<double> c(fine.size());
      for (size_t i = 0; i < fine.size(); ++i) c[i] = pb.cost(fine[i], w);
      auto [u, dn] = grid_minimum(c, nf, nf);
      return Phi{at_log(fu, u), at_log(fd, dn), phi0.curve};
    };
    best = minimum(ones);
    for (size_t r = 0; r < weights.size(); ++r) boot_phi[r] = minimum(weights[r]);
    tau_ok = !tau_at_bound;
  } else {
    lag_note = fmt("motor commands logged at %.0f Hz: too slow to see a lag of tens of ms (50 Hz or more needed)",
                   d.command_rate_hz);
  }

  // Thrust curve factor: a profile over [0, 1] at the time constants found; kept when the data pin it down.
  std::vector<double> curves;
  for (int i = 0; i <= 10; ++i) curves.push_back(0.1 * i);
  std::vector<BlockStats> cs;
  for (double f : curves) cs.push_back(pb.stats({best.tau_up, best.tau_down, f}));
  auto curve_min = [&](const std::vector<double>& w) {
    std::vector<double> c;
    for (const auto& s : cs) c.push_back(pb.cost(s, w));
    return 0.1 * grid_minimum_1d(c);
  };
  const double curve_fit = curve_min(ones);
  std::vector<double> boot_curve;
  for (const auto& w : weights) boot_curve.push_back(curve_min(w));
  const Spread curve_sp = spread(boot_curve);
  double cmin = 1, cmax = 0;
  for (size_t k = 0; k < d.size(); ++k)
    if (d.use[k])
      for (const auto& c : d.command) cmin = std::min(cmin, c[k]), cmax = std::max(cmax, c[k]);
  const bool curve_ok = std::isfinite(curve_sp.std) && curve_sp.std < 0.1 && pb.blocks() >= 8;

  // The linear parameters at the chosen motor model, and their bootstrap (motor model refitted per replicate).
  const Phi chosen{tau_ok ? best.tau_up : phi0.tau_up, tau_ok ? best.tau_down : phi0.tau_down,
                   curve_ok ? curve_fit : phi0.curve};
  const BlockStats st = pb.stats(chosen);
  const Params p0 = params_from(pb, st, ones, chosen, base, true);
  std::vector<Params> boot;
  for (size_t r = 0; r < weights.size(); ++r) {
    // Each replicate's time constants come from its own grid minimum; its linear fits are redone on the
    // chosen motor model (the time constants' spread, ~1%, barely moves them).
    Params p = params_from(pb, st, weights[r], chosen, base, true);
    if (tau_ok) p.tau_up = boot_phi[r].tau_up, p.tau_down = boot_phi[r].tau_down;
    if (curve_ok) p.curve = boot_curve[r];
    boot.push_back(p);
  }
  auto sp = [&](double Params::*f) {
    std::vector<double> v;
    for (const auto& b : boot) v.push_back(b.*f);
    return spread(v);
  };

  // A bootstrap over a handful of blocks says nothing about the spread.
  const std::string few_blocks =
      pb.blocks() < 8 ? fmt("only %.0f blocks of 0.5 s in the air: too few for an uncertainty", pb.blocks()) : "";
  auto add = [&](std::string key, std::string unit, double fitted, Spread s, double base_v, double max_rel,
                 std::string why_not) {
    if (why_not.empty()) why_not = few_blocks;
    Estimate e;
    e.key = std::move(key), e.unit = std::move(unit), e.fitted = fitted, e.base = base_v;
    const bool ok = std::isfinite(fitted) && fitted > 0 && std::isfinite(s.std) && s.std <= max_rel * std::abs(fitted);
    e.identified = ok && why_not.empty();
    e.value = e.identified ? fitted : base_v;
    e.std = e.identified ? s.std : 0;
    if (!e.identified) {
      if (!why_not.empty())
        e.note = why_not + (why_not == few_blocks && std::isfinite(fitted) ? fmt(" (fit %.4g)", fitted) : "");
      else if (!std::isfinite(fitted))
        e.note = "no fit (the regressor never varied)";
      else if (!(fitted > 0))
        e.note = "the fit is not physical (" + fmt("%.4g", fitted) + ")";
      else
        e.note = fmt("too uncertain: fit %.4g", fitted) + fmt(" +- %.0f%% (1 sigma)", 100 * s.std / std::abs(fitted));
      e.note += "; base value kept";
    }
    res.estimates.push_back(e);
    return e.identified;
  };

  const bool tmax_ok = add("motor_model.max_thrust", "N", p0.tmax, sp(&Params::tmax), bm.max_thrust, 0.15, "");
  {
    Estimate e;
    e.key = "motor_model.thrust_curve_factor", e.unit = "", e.fitted = curve_fit, e.base = bm.thrust_curve_factor;
    e.identified = curve_ok && few_blocks.empty();
    e.value = curve_ok ? curve_fit : bm.thrust_curve_factor;
    e.std = curve_ok ? curve_sp.std : 0;
    if (curve_ok && (curve_fit <= 0.0 || curve_fit >= 1.0))
      e.note = "at the bound of [0, 1] in every bootstrap replicate";
    if (!e.identified)
      e.note = fmt("the commands spanned only %.2f..%.2f in the air", cmin, cmax) +
               fmt(" (fit %.2f +- %.2f): base value kept, max thrust is at the base curve", curve_fit, curve_sp.std);
    res.estimates.push_back(e);
  }
  const std::string tau_why = !lag_visible   ? lag_note
                              : tau_at_bound ? "the best fit lies at the search bound (3 ms .. 300 ms)"
                                             : "";
  add("motor_model.time_constant_up", "s", lag_visible ? best.tau_up : kNaN, sp(&Params::tau_up), bm.time_constant_up,
      0.3, tau_why);
  add("motor_model.time_constant_down", "s", lag_visible ? best.tau_down : kNaN, sp(&Params::tau_down),
      bm.time_constant_down, 0.3, tau_why);
  const std::string need_thrust = tmax_ok ? "" : "needs the max thrust, which was not identified";
  const bool ixx = add("inertia[0][0]", "kg m^2", p0.ixx, sp(&Params::ixx), base.inertia(0, 0), 0.25, need_thrust);
  const bool iyy = add("inertia[1][1]", "kg m^2", p0.iyy, sp(&Params::iyy), base.inertia(1, 1), 0.25, need_thrust);
  // I_zz and c_q: yaw sees only their ratio. Recompute with I_zz scaled only when roll and pitch were identified.
  const Params pz = params_from(pb, st, ones, chosen, base, ixx && iyy);
  std::vector<double> bz, bq;
  for (size_t r = 0; r < weights.size(); ++r) {
    const Params p = params_from(pb, st, weights[r], chosen, base, ixx && iyy);
    bz.push_back(p.izz), bq.push_back(p.cq);
  }
  {
    Estimate e;
    e.key = "inertia[2][2]", e.unit = "kg m^2", e.fitted = pz.izz, e.base = base.inertia(2, 2);
    e.identified = ixx && iyy;
    e.value = e.identified ? pz.izz : e.base;
    e.std = e.identified ? spread(bz).std : 0;
    e.note = e.identified ? "not seen on its own (yaw gives c_q/I_zz only): the base I_zz scaled as I_xx and I_yy"
                          : "yaw gives c_q/I_zz only, and roll/pitch inertia were not identified; base value kept";
    res.estimates.push_back(e);
  }
  {
    const Spread s = spread(bq);
    double wz = 0, nz = 0;
    for (size_t k = 0; k < d.size(); ++k)
      if (d.use[k]) wz += d.gyro[k].z() * d.gyro[k].z(), nz += 1;
    const std::string why = !tmax_ok ? need_thrust : "";
    if (!add("motor_model.torque_coefficient", "m", pz.cq, s, bm.torque_coefficient, 0.3, why))
      res.estimates.back().note +=
          fmt(" (yaw rate RMS %.3f rad/s in the air: little yaw excitation)", std::sqrt(wz / std::max(1.0, nz)));
  }
  const std::string no_vel = pb.cols(kDragX) > 0 ? "" : "no velocity estimate (vehicle_local_position) in the log";
  double vmax[3] = {0, 0, 0};
  for (size_t k = 0; k < d.size(); ++k)
    if (d.use[k])
      for (int i = 0; i < 3; ++i) vmax[i] = std::max(vmax[i], std::abs((d.attitude[k].conjugate() * d.velocity[k])[i]));
  const char* dk[3] = {"drag.linear[0]", "drag.linear[1]", "drag.linear[2]"};
  const double dfit[3] = {p0.cx, p0.cy, p0.cz};
  double Params::*df[3] = {&Params::cx, &Params::cy, &Params::cz};
  for (int i = 0; i < 3; ++i) {
    // Drag is a small force: below 0.3 m/s it hides under the accelerometer's bias.
    const std::string why = !no_vel.empty() ? no_vel
                            : vmax[i] < 0.3 ? fmt("body speed only up to %.2f m/s (0.3 needed)", vmax[i])
                                            : "";
    if (!add(dk[i], "N/(m/s)", dfit[i], sp(df[i]), base.drag_linear[i], 0.5, why) && why.empty())
      res.estimates.back().note += fmt(" (body speed up to %.2f m/s)", vmax[i]);
  }

  // The identified robot: the base's geometry, sensors and contact; identical motors.
  sim::RobotConfig r = base;
  r.mass = o.mass;
  auto value = [&](const std::string& key) {
    for (const auto& e : res.estimates)
      if (e.key == key) return e.value;
    throw std::logic_error("sysid: no estimate " + key);
  };
  for (auto& m : r.motors) {
    m.max_thrust = value("motor_model.max_thrust");
    m.thrust_curve_factor = std::clamp(value("motor_model.thrust_curve_factor"), 0.0, 1.0);
    m.time_constant_up = value("motor_model.time_constant_up");
    m.time_constant_down = value("motor_model.time_constant_down");
    m.torque_coefficient = value("motor_model.torque_coefficient");
  }
  r.inertia(0, 0) = value("inertia[0][0]");
  r.inertia(1, 1) = value("inertia[1][1]");
  r.inertia(2, 2) = value("inertia[2][2]");
  for (int i = 0; i < 3; ++i) r.drag_linear[i] = value(dk[i]);
  r.name = base.name + "_sysid";
  sim::validate_robot_config(r);
  res.robot = r;
  return res;
}

}  // namespace nnfc::sysid
