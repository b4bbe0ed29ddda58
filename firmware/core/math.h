// Small float math for the flight stack: 3-vectors, 3x3 matrices, Hamilton unit quaternions (w, x, y, z)
// that rotate body FRD vectors into world NED (CONVENTIONS.md). Header-only, no allocation.
#pragma once
#include <math.h>

namespace nnfc::core {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kGravity = 9.80665f;  // m/s^2, +z (down) in NED

template <class T>
constexpr T clamp(T v, T lo, T hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

struct Vec3 {
  float x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  static Vec3 from(const float v[3]) { return {v[0], v[1], v[2]}; }
  void to(float v[3]) const {
    v[0] = x;
    v[1] = y;
    v[2] = z;
  }
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3 operator/(float s) const { return {x / s, y / s, z / s}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  Vec3& operator*=(float s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr float dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  constexpr Vec3 cross(const Vec3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  constexpr Vec3 emult(const Vec3& o) const { return {x * o.x, y * o.y, z * o.z}; }
  float norm() const { return sqrtf(dot(*this)); }
  constexpr float norm_squared() const { return dot(*this); }
  Vec3 normalized() const {
    float n = norm();
    return n > 0 ? *this / n : Vec3{};
  }
  bool finite() const { return isfinite(x) && isfinite(y) && isfinite(z); }
};
constexpr Vec3 operator*(float s, const Vec3& v) { return v * s; }

struct Mat3 {
  float m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  static constexpr Mat3 identity() {
    Mat3 r;
    r.m[0][0] = r.m[1][1] = r.m[2][2] = 1;
    return r;
  }
  static constexpr Mat3 diag(const Vec3& d) {
    Mat3 r;
    r.m[0][0] = d.x;
    r.m[1][1] = d.y;
    r.m[2][2] = d.z;
    return r;
  }
  constexpr float operator()(int r, int c) const { return m[r][c]; }
  float& operator()(int r, int c) { return m[r][c]; }
  constexpr Vec3 row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
  constexpr Vec3 col(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
  constexpr Vec3 operator*(const Vec3& v) const { return {row(0).dot(v), row(1).dot(v), row(2).dot(v)}; }
  constexpr Mat3 operator*(const Mat3& o) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][0] * o.m[0][j] + m[i][1] * o.m[1][j] + m[i][2] * o.m[2][j];
    return r;
  }
  constexpr Mat3 transposed() const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
    return r;
  }
};

struct Quat {
  float w = 1, x = 0, y = 0, z = 0;
  constexpr Quat() = default;
  constexpr Quat(float w_, float x_, float y_, float z_) : w(w_), x(x_), y(y_), z(z_) {}
  static Quat from(const float q[4]) { return {q[0], q[1], q[2], q[3]}; }
  void to(float q[4]) const {
    q[0] = w;
    q[1] = x;
    q[2] = y;
    q[3] = z;
  }
  constexpr Vec3 imag() const { return {x, y, z}; }

  // Hamilton product: (a*b) rotates by b first, then by a.
  constexpr Quat operator*(const Quat& b) const {
    return {w * b.w - x * b.x - y * b.y - z * b.z, w * b.x + x * b.w + y * b.z - z * b.y,
            w * b.y - x * b.z + y * b.w + z * b.x, w * b.z + x * b.y - y * b.x + z * b.w};
  }
  constexpr Quat conjugate() const { return {w, -x, -y, -z}; }
  float norm() const { return sqrtf(w * w + x * x + y * y + z * z); }
  Quat normalized() const {
    float n = norm();
    return n > 0 ? Quat{w / n, x / n, y / n, z / n} : Quat{};
  }
  // Same rotation with w >= 0 (the shorter way round).
  constexpr Quat canonical() const { return w < 0 ? Quat{-w, -x, -y, -z} : *this; }
  bool finite() const { return isfinite(w) && isfinite(x) && isfinite(y) && isfinite(z); }

  // v_world = q (x) v_body (x) q*
  constexpr Vec3 rotate(const Vec3& v) const {
    Vec3 u = imag();
    Vec3 t = u.cross(v) * 2.f;
    return v + t * w + u.cross(t);
  }
  constexpr Vec3 rotate_inverse(const Vec3& v) const { return conjugate().rotate(v); }

  // Rotation matrix R (body -> world), R*v_body = v_world.
  constexpr Mat3 to_dcm() const {
    Mat3 r;
    float ww = w * w, xx = x * x, yy = y * y, zz = z * z;
    r.m[0][0] = ww + xx - yy - zz;
    r.m[0][1] = 2 * (x * y - w * z);
    r.m[0][2] = 2 * (x * z + w * y);
    r.m[1][0] = 2 * (x * y + w * z);
    r.m[1][1] = ww - xx + yy - zz;
    r.m[1][2] = 2 * (y * z - w * x);
    r.m[2][0] = 2 * (x * z - w * y);
    r.m[2][1] = 2 * (y * z + w * x);
    r.m[2][2] = ww - xx - yy + zz;
    return r;
  }
  static Quat from_dcm(const Mat3& r);
  // Axis-angle vector (axis * angle, rad) -> quaternion.
  static Quat from_rotation_vector(const Vec3& v) {
    float a = v.norm();
    if (a < 1e-7f) return Quat{1.f, 0.5f * v.x, 0.5f * v.y, 0.5f * v.z}.normalized();
    float s = sinf(0.5f * a) / a;
    return {cosf(0.5f * a), v.x * s, v.y * s, v.z * s};
  }
  // Inverse of from_rotation_vector for the canonical quaternion (angle in [0, pi]).
  Vec3 to_rotation_vector() const {
    Quat q = canonical();
    float s = q.imag().norm();
    if (s < 1e-7f) return q.imag() * 2.f;
    float a = 2.f * atan2f(s, q.w);
    return q.imag() * (a / s);
  }
  // Z-Y-X (yaw, pitch, roll) Euler angles, rad, as PX4's Eulerf.
  static Quat from_euler(float roll, float pitch, float yaw) {
    float cr = cosf(roll / 2), sr = sinf(roll / 2), cp = cosf(pitch / 2), sp = sinf(pitch / 2);
    float cy = cosf(yaw / 2), sy = sinf(yaw / 2);
    return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy};
  }
  float roll() const { return atan2f(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)); }
  float pitch() const { return asinf(clamp(2 * (w * y - z * x), -1.f, 1.f)); }
  float yaw() const { return atan2f(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)); }
  // Shortest rotation taking unit vector a onto unit vector b.
  static Quat from_two_vectors(const Vec3& a, const Vec3& b);
};

inline Quat Quat::from_dcm(const Mat3& r) {
  float tr = r.m[0][0] + r.m[1][1] + r.m[2][2];
  Quat q;
  if (tr > 0) {
    float s = sqrtf(tr + 1.f) * 2.f;
    q = {0.25f * s, (r.m[2][1] - r.m[1][2]) / s, (r.m[0][2] - r.m[2][0]) / s, (r.m[1][0] - r.m[0][1]) / s};
  } else if (r.m[0][0] > r.m[1][1] && r.m[0][0] > r.m[2][2]) {
    float s = sqrtf(1.f + r.m[0][0] - r.m[1][1] - r.m[2][2]) * 2.f;
    q = {(r.m[2][1] - r.m[1][2]) / s, 0.25f * s, (r.m[0][1] + r.m[1][0]) / s, (r.m[0][2] + r.m[2][0]) / s};
  } else if (r.m[1][1] > r.m[2][2]) {
    float s = sqrtf(1.f + r.m[1][1] - r.m[0][0] - r.m[2][2]) * 2.f;
    q = {(r.m[0][2] - r.m[2][0]) / s, (r.m[0][1] + r.m[1][0]) / s, 0.25f * s, (r.m[1][2] + r.m[2][1]) / s};
  } else {
    float s = sqrtf(1.f + r.m[2][2] - r.m[0][0] - r.m[1][1]) * 2.f;
    q = {(r.m[1][0] - r.m[0][1]) / s, (r.m[0][2] + r.m[2][0]) / s, (r.m[1][2] + r.m[2][1]) / s, 0.25f * s};
  }
  return q.normalized().canonical();
}

inline Quat Quat::from_two_vectors(const Vec3& a, const Vec3& b) {
  Vec3 c = a.cross(b);
  float d = a.dot(b);
  if (d < -0.999999f) {  // opposite: any perpendicular axis
    Vec3 axis = fabsf(a.x) < 0.9f ? a.cross(Vec3{1, 0, 0}) : a.cross(Vec3{0, 1, 0});
    axis = axis.normalized();
    return {0.f, axis.x, axis.y, axis.z};
  }
  return Quat{1.f + d, c.x, c.y, c.z}.normalized();
}

inline float wrap_pi(float a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

}  // namespace nnfc::core
