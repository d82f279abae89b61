#include "racsim/model/serial_arm.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "racsim/model/kinematics.h"

namespace racsim::model {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// ---- Spatial vectors in body coordinates ------------------------------------------------

struct Motion {  // angular velocity, linear velocity of the point at the frame origin
  Vector3d w = Vector3d::Zero(), v = Vector3d::Zero();
};
struct Force {  // moment about the frame origin, force
  Vector3d n = Vector3d::Zero(), f = Vector3d::Zero();
};

// The spatial operations written per component: 3-vectors do not fill SSE registers, and
// the scalar form is about half the instructions of Eigen's expressions here.
[[gnu::always_inline]] inline Vector3d crossv(const Vector3d& a, const Vector3d& b) {
  return Vector3d(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}
[[gnu::always_inline]] inline Vector3d mul(const Matrix3d& R, const Vector3d& x) {
  return Vector3d(R(0, 0) * x(0) + R(0, 1) * x(1) + R(0, 2) * x(2), R(1, 0) * x(0) + R(1, 1) * x(1) + R(1, 2) * x(2),
                  R(2, 0) * x(0) + R(2, 1) * x(1) + R(2, 2) * x(2));
}
[[gnu::always_inline]] inline Vector3d mul_t(const Matrix3d& R, const Vector3d& x) {  // R^T x
  return Vector3d(R(0, 0) * x(0) + R(1, 0) * x(1) + R(2, 0) * x(2), R(0, 1) * x(0) + R(1, 1) * x(1) + R(2, 1) * x(2),
                  R(0, 2) * x(0) + R(1, 2) * x(1) + R(2, 2) * x(2));
}
[[gnu::always_inline]] inline Vector3d add(const Vector3d& a, const Vector3d& b) { return Vector3d(a(0) + b(0), a(1) + b(1), a(2) + b(2)); }
[[gnu::always_inline]] inline Vector3d scaled(const Vector3d& a, double s) { return Vector3d(a(0) * s, a(1) * s, a(2) * s); }

[[gnu::always_inline]] inline Motion operator+(const Motion& a, const Motion& b) { return {add(a.w, b.w), add(a.v, b.v)}; }
[[gnu::always_inline]] inline Motion operator*(const Motion& a, double s) { return {scaled(a.w, s), scaled(a.v, s)}; }
[[gnu::always_inline]] inline Force& operator+=(Force& a, const Force& b) {
  a.n = add(a.n, b.n);
  a.f = add(a.f, b.f);
  return a;
}
// Motion cross motion: (w1, v1) x (w2, v2) = (w1 x w2, w1 x v2 + v1 x w2).
[[gnu::always_inline]] inline Motion cross(const Motion& a, const Motion& b) {
  return {crossv(a.w, b.w), add(crossv(a.w, b.v), crossv(a.v, b.w))};
}
// Motion cross force: (w, v) x* (n, f) = (w x n + v x f, w x f).
[[gnu::always_inline]] inline Force cross_star(const Motion& a, const Force& b) {
  return {add(crossv(a.w, b.n), crossv(a.v, b.f)), crossv(a.w, b.f)};
}
[[gnu::always_inline]] inline double dot(const Motion& a, const Force& b) {
  return a.w(0) * b.n(0) + a.w(1) * b.n(1) + a.w(2) * b.n(2) + a.v(0) * b.f(0) + a.v(1) * b.f(1) + a.v(2) * b.f(2);
}

// The spatial inertia (m, h = m c, I about the origin) applied to a motion.
[[gnu::always_inline]] inline Force inertia_times(double m, const Vector3d& h, const Matrix3d& I, const Motion& x) {
  const Vector3d hv = crossv(h, x.v), hw = crossv(h, x.w);
  return {add(mul(I, x.w), hv), Vector3d(m * x.v(0) - hw(0), m * x.v(1) - hw(1), m * x.v(2) - hw(2))};
}

// Parent -> child for motions; child -> parent for forces. R: the child's axes in the
// parent's coordinates; p: the child's origin in the parent's coordinates.
[[gnu::always_inline]] inline Motion to_child(const Matrix3d& R, const Vector3d& p, const Motion& x) {
  return {mul_t(R, x.w), mul_t(R, add(x.v, crossv(x.w, p)))};
}
[[gnu::always_inline]] inline Force to_parent(const Matrix3d& R, const Vector3d& p, const Force& x) {
  const Vector3d f = mul(R, x.f);
  return {add(mul(R, x.n), crossv(p, f)), f};
}

Matrix3d skew(const Vector3d& a) {
  Matrix3d s;
  s << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return s;
}

[[gnu::always_inline]] inline Motion twist_of(const Eigen::Matrix<double, 6, kMaxJoints>& S, int i) {
  return {S.col(i).head<3>(), S.col(i).tail<3>()};
}

// The two-velocity outward step to body i (joint twist S): its velocity v from q', its reference
// velocity v_r from v, and the reference acceleration a_r = X a_r + S a_i + v_r x S q'_i.
[[gnu::always_inline]] inline void outward(const Matrix3d& R, const Vector3d& p, const Motion& S, double qd,
                                           double v, double a, Motion& vel, Motion& velr, Motion& accr) {
  vel = to_child(R, p, vel) + S * qd;
  velr = to_child(R, p, velr) + S * v;
  accr = to_child(R, p, accr) + S * a + cross(velr, S * qd);
}

// x = M⁻¹ b with the factor ldl_solve left in M and inv: L y = b, z = D⁻¹ y, then L^T x = z.
template <int N>
[[gnu::always_inline]] inline void ldl_substitute(const double* M, int ld, int n_runtime, const double* inv, const double* b, double* x) {
  const int n = N > 0 ? N : n_runtime;
  auto at = [M, ld](int i, int j) { return M[i + j * ld]; };
  for (int i = 0; i < n; ++i) x[i] = b[i];
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < i; ++k) x[i] -= at(i, k) * x[k];
  for (int i = 0; i < n; ++i) x[i] *= inv[i];
  for (int i = n - 1; i >= 0; --i)
    for (int k = i + 1; k < n; ++k) x[i] -= at(k, i) * x[k];
}

// x = M⁻¹ b for a symmetric positive definite M (column-major, leading dimension ld), by
// M = L D L^T: the unit lower triangle L left below M's diagonal, the inverses of D in inv. No
// square root, one division per joint: the factor's chain of dependent operations (each column
// waits for the one before) is the solve's latency, and a square root was half of each link of it.
// The upper triangle is overwritten (with L D). N: the joint count fixed at compile time (the
// loops unrolled), or 0 for n. Not positive definite: x and inv are NaN.
template <int N>
[[gnu::always_inline]] inline void ldl_solve(double* M, int ld, int n_runtime, const double* b, double* x, double* inv) {
  const int n = N > 0 ? N : n_runtime;
  auto at = [M, ld](int i, int j) -> double& { return M[i + j * ld]; };
  double D[kMaxJoints];
  for (int j = 0; j < n; ++j) {
    double d = at(j, j);
    for (int k = 0; k < j; ++k) {  // w_k = L(j, k) D_k, kept above the diagonal (row k, column j)
      const double w = at(j, k) * D[k];
      at(k, j) = w;
      d -= at(j, k) * w;
    }
    if (!(d > 0)) {  // not positive definite
      for (int i = 0; i < n; ++i) x[i] = inv[i] = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    D[j] = d;
    inv[j] = 1.0 / d;
    for (int i = j + 1; i < n; ++i) {
      double s = at(i, j);
      for (int k = 0; k < j; ++k) s -= at(i, k) * at(k, j);
      at(i, j) = s * inv[j];
    }
  }
  ldl_substitute<N>(M, ld, n, inv, b, x);
}

// f(std::integral_constant<int, N>) with the joint count N fixed at compile time for the arms
// people simulate (n = 2..7: the kernels' loops unrolled), N = 0 (n at run time) for any other.
template <class F>
decltype(auto) with_joint_count(int n, F&& f) {
  switch (n) {
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    default: return f(std::integral_constant<int, 0>{});
  }
}

// Run-time dispatch of the forward dynamics' kernels (SerialArm::avx2): built where the compiler
// targets x86-64 below AVX2 (Debian's baseline), used where the CPU has AVX2.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define RACSIM_SERIAL_AVX2 1
bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
std::atomic<bool> g_avx2{cpu_has_avx2()};
#else
#define RACSIM_SERIAL_AVX2 0
bool cpu_has_avx2() { return false; }
std::atomic<bool> g_avx2{false};
#endif

}  // namespace

bool SerialArm::avx2() { return g_avx2.load(std::memory_order_relaxed); }
void SerialArm::set_avx2(bool on) { g_avx2.store(on && cpu_has_avx2(), std::memory_order_relaxed); }

DriveTerms SerialDescription::drive_terms() const {
  DriveTerms t;
  for (const auto& l : links) {
    t.armature = t.armature || l.Jm != 0;
    t.viscous = t.viscous || l.B != 0 || l.damping != 0;
    t.coulomb = t.coulomb || l.Tc_pos != 0 || l.Tc_neg != 0 || l.friction != 0;
  }
  return t;
}

namespace {

// A plane rotation Rx(β) (cos β, sin β) by its kind: a quarter or half turn (cos β and sin β
// exactly 0 and ±1, as the description makes them: model/serial_description.h) is a permutation of
// two components with a sign. The products with an exact 0 or ±1 are left out: the same bits for
// finite values (but the sign of a zero).
enum class Turn : unsigned char { none, quarter, minus_quarter, half, other };
Turn turn_of(double cb, double sb) {
  if (cb == 1 && sb == 0) return Turn::none;
  if (cb == 0 && sb == 1) return Turn::quarter;
  if (cb == 0 && sb == -1) return Turn::minus_quarter;
  if (cb == -1 && sb == 0) return Turn::half;
  return Turn::other;
}

// (o1, o2) = Rx(β) (y1, y2) on components 1 and 2; Rx(β)^T with `transposed`.
template <bool transposed>
[[gnu::always_inline]] inline void turn_x(Turn t, double cb, double sb, double y1, double y2, double& o1, double& o2) {
  switch (t) {
    case Turn::none: o1 = y1, o2 = y2; return;
    case Turn::quarter:  // cos β = 0, sin β = 1
      if (transposed) o1 = y2, o2 = -y1; else o1 = -y2, o2 = y1;
      return;
    case Turn::minus_quarter:  // sin β = −1
      if (transposed) o1 = -y2, o2 = y1; else o1 = y2, o2 = -y1;
      return;
    case Turn::half: o1 = -y1, o2 = -y2; return;
    case Turn::other: break;
  }
  if (transposed) o1 = cb * y1 + sb * y2, o2 = cb * y2 - sb * y1;
  else o1 = cb * y1 - sb * y2, o2 = sb * y1 + cb * y2;
}

// The pose of every body frame in its parent's at one configuration.
struct BodyFrames {
  Matrix3d R[kMaxJoints];
  Vector3d p[kMaxJoints];
  // A standard DH link's R = Rz(θ) Rx(α) as its two plane rotations (dh): cos and sin of θ and α.
  bool dh[kMaxJoints] = {};
  Turn turn[kMaxJoints] = {};  // Rx(α)'s kind
  double c[kMaxJoints], s[kMaxJoints], ca[kMaxJoints], sa[kMaxJoints];
};

}  // namespace

struct SerialArm::Frames : BodyFrames {};

namespace {

// R^T x and R x for body i's rotation: a DH link's by its two plane rotations (8 products, not 9,
// and shorter chains), any other's as the matrix.
[[gnu::always_inline]] inline Vector3d rot_t(const BodyFrames& f, int i, const Vector3d& x) {
  if (!f.dh[i]) return mul_t(f.R[i], x);
  const double y1 = f.c[i] * x(1) - f.s[i] * x(0);  // Rz(θ)^T, then Rx(α)^T
  double o1, o2;
  turn_x<true>(f.turn[i], f.ca[i], f.sa[i], y1, x(2), o1, o2);
  return Vector3d(f.c[i] * x(0) + f.s[i] * x(1), o1, o2);
}
[[gnu::always_inline]] inline Vector3d rot(const BodyFrames& f, int i, const Vector3d& x) {
  if (!f.dh[i]) return mul(f.R[i], x);
  double y1, y2;  // Rx(α), then Rz(θ)
  turn_x<false>(f.turn[i], f.ca[i], f.sa[i], x(1), x(2), y1, y2);
  return Vector3d(f.c[i] * x(0) - f.s[i] * y1, f.s[i] * x(0) + f.c[i] * y1, y2);
}
[[gnu::always_inline]] inline Motion to_child(const BodyFrames& f, int i, const Motion& x) {
  return {rot_t(f, i, x.w), rot_t(f, i, add(x.v, crossv(x.w, f.p[i])))};
}
[[gnu::always_inline]] inline Force to_parent(const BodyFrames& f, int i, const Force& x) {
  const Vector3d fp = rot(f, i, x.f);
  return {add(rot(f, i, x.n), crossv(f.p[i], fp)), fp};
}

// Rows and columns (0, 1) of a symmetric matrix turned by [[c, -s], [s, c]]; a02, a12: the third
// column's (for another pair of axes, the entries named in that pair's order).
[[gnu::always_inline]] inline void turn_plane(double c, double s, double& a00, double& a01, double& a11, double& a02,
                                        double& a12) {
  const double b00 = c * c * a00 - 2 * c * s * a01 + s * s * a11, b11 = s * s * a00 + 2 * c * s * a01 + c * c * a11;
  const double b01 = c * s * (a00 - a11) + (c * c - s * s) * a01;
  const double b02 = c * a02 - s * a12, b12 = s * a02 + c * a12;
  a00 = b00, a01 = b01, a11 = b11, a02 = b02, a12 = b12;
}
// Rows and columns 1, 2 of a symmetric matrix turned by Rx(β) of kind t (a01, a02: the first column's).
[[gnu::always_inline]] inline void turn_plane_x(Turn t, double cb, double sb, double& a11, double& a12, double& a22,
                                                double& a01, double& a02) {
  switch (t) {
    case Turn::none: return;
    case Turn::quarter: {
      const double b11 = a22, b12 = -a12, b22 = a11, b01 = -a02, b02 = a01;
      a11 = b11, a12 = b12, a22 = b22, a01 = b01, a02 = b02;
      return;
    }
    case Turn::minus_quarter: {
      const double b11 = a22, b12 = -a12, b22 = a11, b01 = a02, b02 = -a01;
      a11 = b11, a12 = b12, a22 = b22, a01 = b01, a02 = b02;
      return;
    }
    case Turn::half: a01 = -a01, a02 = -a02; return;
    case Turn::other: turn_plane(cb, sb, a11, a12, a22, a01, a02); return;
  }
}
[[gnu::always_inline]] inline Matrix3d symmetric_of(double a00, double a01, double a02, double a11, double a12, double a22) {
  Matrix3d B;
  B << a00, a01, a02, a01, a11, a12, a02, a12, a22;
  return B;
}

// Which components of a pose's offset p can be other than zero (bit k: p(k)), a constant of the
// kernels: the joint-frame kernels leave the products with the zero ones out (the same bits for
// finite values, but the sign of a zero).
using OffsetMask = unsigned char;
template <OffsetMask K>
using Offsets = std::integral_constant<OffsetMask, K>;
// f(Offsets<K>) for the pose of link i in its parent: a body frame's offset may be anything.
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_offset(const BodyFrames&, int, F&& f) { return f(Offsets<7>{}); }

// The composite-rigid-body algorithm's step from link i to its parent, in either frames' form
// (BodyFrames, JointFramesData: rot, similar, p and with_offset of the pose of i in its parent):
// the subtree's mass mc, first moment hc and inertia Icmp carried to the parent's frame and added
// to its own, I' = R I R^T − m [p]×² − [p]×[Rh]× − [Rh]×[p]× with [a]×[b]× = b a^T − (a·b) 1.
template <class Poses>
[[gnu::always_inline]] inline void carry_composite(const Poses& fr, int i, double* mc, Vector3d* hc, Matrix3d* Icmp) {
  const Vector3d& p = fr.p[i];
  const Vector3d Rh = rot(fr, i, hc[i]);
  const double m = mc[i];
  const Matrix3d S = similar(fr, i, Icmp[i]);
  Matrix3d& parent = Icmp[i - 1];
  const Vector3d mp = with_offset(fr, i, [&](auto K) __attribute__((always_inline)) {
    constexpr OffsetMask mask = decltype(K)::value;
    constexpr bool nz[3] = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    double pp = 0, pRh = 0;
    for (int a = 0; a < 3; ++a)
      if (nz[a]) pp += p(a) * p(a), pRh += p(a) * Rh(a);
    const double k = m * pp + 2 * pRh;
    for (int a = 0; a < 3; ++a)  // the six entries of a symmetric matrix, each once
      for (int b = a; b < 3; ++b) {
        double v = S(a, b);
        if (nz[a] && nz[b]) v -= m * (p(a) * p(b));
        if (nz[b]) v -= Rh(a) * p(b);
        if (nz[a]) v -= Rh(b) * p(a);
        if (a == b) v += k;
        parent(a, b) += v;
        if (a != b) parent(b, a) += v;
      }
    return Vector3d(nz[0] ? Rh(0) + m * p(0) : Rh(0), nz[1] ? Rh(1) + m * p(1) : Rh(1), nz[2] ? Rh(2) + m * p(2) : Rh(2));
  });
  mc[i - 1] += m;
  hc[i - 1] = Vector3d(hc[i - 1](0) + mp(0), hc[i - 1](1) + mp(1), hc[i - 1](2) + mp(2));
}

// R A R^T for a symmetric A (the composite inertia carried to the parent): a DH link's by its two
// plane rotations, each on the two rows and columns it turns.
[[gnu::always_inline]] inline Matrix3d similar(const BodyFrames& f, int i, const Matrix3d& A) {
  if (!f.dh[i]) return f.R[i] * A * f.R[i].transpose();
  double a00 = A(0, 0), a01 = A(0, 1), a02 = A(0, 2), a11 = A(1, 1), a12 = A(1, 2), a22 = A(2, 2);
  turn_plane_x(f.turn[i], f.ca[i], f.sa[i], a11, a12, a22, a01, a02);  // Rx(α): axes 1, 2 (the first column carried along)
  turn_plane(f.c[i], f.s[i], a00, a01, a11, a02, a12);                 // Rz(θ): axes 0, 1
  return symmetric_of(a00, a01, a02, a11, a12, a22);
}

// ---- The forward dynamics in joint frames -------------------------------------------------
// Link i's joint frame J_i = B_{i−1} A_i Z_i(q_i), the body frame before P_i: the joint's axis is
// its z, so the joint's twist is a unit vector (revolute (e_z, 0), prismatic (0, e_z)) and every
// product with it a selection. J_{i−1} -> J_i is P_{i−1} A_i Z_i: a constant rotation C_i (a plane
// rotation Rx(β) after a standard DH link) then Rz(q_i), and a constant offset (a prismatic joint
// adds q_i along C_i's z). The links' inertias are carried into their joint frames once
// (update_inertias). Where C_i is a plane rotation (rx), the offset is (a, 0, d), and a quarter or
// half turn is a permutation of two components with a sign (Turn).
struct JointFramesData {
  Matrix3d R[kMaxJoints];  // J_i's axes in J_{i−1} (not filled where rx: the two plane rotations)
  Vector3d p[kMaxJoints];  // J_i's origin in J_{i−1}
  bool rx[kMaxJoints] = {};
  Turn turn[kMaxJoints] = {};
  double c[kMaxJoints], s[kMaxJoints], cb[kMaxJoints], sb[kMaxJoints];  // R = Rx(β) Rz(θ)
};

template <bool transposed>
[[gnu::always_inline]] inline void turn_x(const JointFramesData& f, int i, double y1, double y2, double& o1, double& o2) {
  turn_x<transposed>(f.turn[i], f.cb[i], f.sb[i], y1, y2, o1, o2);
}

// x·y − u·v with each product present only where its factor (y, v) of the masked vector may be
// other than zero (first, second).
[[gnu::always_inline]] inline double masked_difference(bool first, double x, double y, bool second, double u, double v) {
  if (first && second) return x * y - u * v;
  if (first) return x * y;
  if (second) return -(u * v);
  return 0.0;
}
// a × b with b's components outside the mask K zero (the products with them left out).
template <OffsetMask K>
[[gnu::always_inline]] inline Vector3d cross_masked(const Vector3d& a, const Vector3d& b) {
  constexpr bool b0 = K & 1, b1 = K & 2, b2 = K & 4;
  return Vector3d(masked_difference(b2, a(1), b(2), b1, a(2), b(1)), masked_difference(b0, a(2), b(0), b2, a(0), b(2)),
                  masked_difference(b1, a(0), b(1), b0, a(1), b(0)));
}
// b × a, the same mask on b.
template <OffsetMask K>
[[gnu::always_inline]] inline Vector3d masked_cross(const Vector3d& b, const Vector3d& a) {
  constexpr bool b0 = K & 1, b1 = K & 2, b2 = K & 4;
  return Vector3d(masked_difference(b1, b(1), a(2), b2, b(2), a(1)), masked_difference(b2, b(2), a(0), b0, b(0), a(2)),
                  masked_difference(b0, b(0), a(1), b1, b(1), a(0)));
}
// A joint frame after a standard DH link (rx) has its offset in the x-z plane (a, 0, d).
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_offset(const JointFramesData& fr, int i, F&& f) {
  if (fr.rx[i]) return f(Offsets<5>{});
  return f(Offsets<7>{});
}
// x + (w × p) and x + (p × y) for joint i's offset p: the zero components' terms left out.
[[gnu::always_inline]] inline Vector3d plus_cross_offset(const JointFramesData& f, int i, const Vector3d& x, const Vector3d& w) {
  return with_offset(f, i, [&](auto K) __attribute__((always_inline)) {
    return add(x, cross_masked<decltype(K)::value>(w, f.p[i]));
  });
}
[[gnu::always_inline]] inline Vector3d plus_offset_cross(const JointFramesData& f, int i, const Vector3d& x, const Vector3d& y) {
  return with_offset(f, i, [&](auto K) __attribute__((always_inline)) {
    return add(x, masked_cross<decltype(K)::value>(f.p[i], y));
  });
}

[[gnu::always_inline]] inline Vector3d rot_t(const JointFramesData& f, int i, const Vector3d& x) {
  if (!f.rx[i]) return mul_t(f.R[i], x);
  double y1, y2;  // Rx(β)^T, then Rz(θ)^T
  turn_x<true>(f, i, x(1), x(2), y1, y2);
  return Vector3d(f.c[i] * x(0) + f.s[i] * y1, f.c[i] * y1 - f.s[i] * x(0), y2);
}
[[gnu::always_inline]] inline Vector3d rot(const JointFramesData& f, int i, const Vector3d& x) {
  if (!f.rx[i]) return mul(f.R[i], x);
  const double y0 = f.c[i] * x(0) - f.s[i] * x(1), y1 = f.s[i] * x(0) + f.c[i] * x(1);  // Rz(θ), then Rx(β)
  double o1, o2;
  turn_x<false>(f, i, y1, x(2), o1, o2);
  return Vector3d(y0, o1, o2);
}
[[gnu::always_inline]] inline Motion to_child(const JointFramesData& f, int i, const Motion& x) {
  return {rot_t(f, i, x.w), rot_t(f, i, plus_cross_offset(f, i, x.v, x.w))};
}
[[gnu::always_inline]] inline Force to_parent(const JointFramesData& f, int i, const Force& x) {
  const Vector3d fp = rot(f, i, x.f);
  return {plus_offset_cross(f, i, rot(f, i, x.n), fp), fp};
}
// S_{i−1}·F for F = to_parent(f, i, x), the one component of it the parent's joint takes (n_z
// for a revolute joint, f_z for a prismatic one), by the same operations as to_parent's.
[[gnu::always_inline]] inline double parent_component(const JointFramesData& f, int i, const Force& x, bool prismatic) {
  if (f.rx[i]) {  // rot's rows as written there
    const double y1f = f.s[i] * x.f(0) + f.c[i] * x.f(1);
    double fp1, fz;
    turn_x<false>(f, i, y1f, x.f(2), fp1, fz);
    if (prismatic) return fz;
    const double fp0 = f.c[i] * x.f(0) - f.s[i] * x.f(1);
    const double y1n = f.s[i] * x.n(0) + f.c[i] * x.n(1);
    double n1, nz;
    turn_x<false>(f, i, y1n, x.n(2), n1, nz);
    // nz + (p × fp)_z, p(0) fp1 − p(1) fp0 with the zero offsets' products left out.
    const Vector3d fpv(fp0, fp1, fz);
    return plus_offset_cross(f, i, Vector3d(0, 0, nz), fpv)(2);
  }
  const Vector3d& p = f.p[i];
  const Matrix3d& R = f.R[i];
  if (prismatic) return R(2, 0) * x.f(0) + R(2, 1) * x.f(1) + R(2, 2) * x.f(2);
  const double fp0 = R(0, 0) * x.f(0) + R(0, 1) * x.f(1) + R(0, 2) * x.f(2);
  const double fp1 = R(1, 0) * x.f(0) + R(1, 1) * x.f(1) + R(1, 2) * x.f(2);
  return (R(2, 0) * x.n(0) + R(2, 1) * x.n(1) + R(2, 2) * x.n(2)) + (p(0) * fp1 - p(1) * fp0);
}

// R A R^T for a symmetric A: where R = Rx(β) Rz(θ), Rz's turn of axes 0, 1 first, then Rx's of 1, 2.
[[gnu::always_inline]] inline Matrix3d similar(const JointFramesData& f, int i, const Matrix3d& A) {
  if (!f.rx[i]) return f.R[i] * A * f.R[i].transpose();
  double a00 = A(0, 0), a01 = A(0, 1), a02 = A(0, 2), a11 = A(1, 1), a12 = A(1, 2), a22 = A(2, 2);
  turn_plane(f.c[i], f.s[i], a00, a01, a11, a02, a12);  // Rz(θ): axes 0, 1
  turn_plane_x(f.turn[i], f.cb[i], f.sb[i], a11, a12, a22, a01, a02);  // Rx(β): axes 1, 2 (the first column carried along)
  return symmetric_of(a00, a01, a02, a11, a12, a22);
}

}  // namespace

struct SerialArm::JointFrames : JointFramesData {};

SerialArm::SerialArm(std::shared_ptr<const SerialDescription> d, const DisturbanceConfig& dist,
                     std::optional<DriveTerms> terms)
    : d_(std::move(d)), n_(d_->dof()), terms_(terms.value_or(d_->drive_terms())), dist_(dist) {
  if (n_ < 1 || n_ > kMaxJoints)
    throw std::invalid_argument(d_->source + ": " + std::to_string(n_) + " joints; racsim takes 1 to " +
                                std::to_string(kMaxJoints));
  d_const_ = dist.constant.expand<JVec>(n_);
  d_amp_ = dist.sine ? dist.sine->amplitude.expand<JVec>(n_) : JVec::Zero(n_);
  S_.setZero();
  mass_.resize(n_);
  armature_.resize(n_), Fv_.resize(n_), Fcp_.resize(n_), Fcn_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const SerialLink& l = d_->links[static_cast<std::size_t>(i)];
    const Vector3d axis = l.RP.transpose() * Vector3d::UnitZ();
    if (l.prismatic) {
      S_.col(i) << Vector3d::Zero(), axis;
    } else {
      S_.col(i) << axis, axis.cross(l.RP.transpose() * l.pP);
    }
    mass_(i) = l.m;
    dh_[i] = !l.prismatic && l.RA == Matrix3d::Identity() && l.pA.isZero(0) && l.RP(0, 0) == 1 && l.RP(0, 1) == 0 &&
             l.RP(0, 2) == 0 && l.RP(1, 0) == 0 && l.RP(2, 0) == 0 && l.pP(1) == 0;
    // J_{i−1} -> J_i: P_{i−1} A_i, then Z_i (P_{−1} = the identity: J_0's parent is the world).
    const Matrix3d RPp = i > 0 ? d_->links[static_cast<std::size_t>(i - 1)].RP : Matrix3d::Identity();
    const Vector3d pPp = i > 0 ? d_->links[static_cast<std::size_t>(i - 1)].pP : Vector3d::Zero();
    jC_[i] = RPp * l.RA;
    jc_[i] = pPp + RPp * l.pA;
    jrx_[i] = !l.prismatic && jC_[i](0, 0) == 1 && jC_[i](0, 1) == 0 && jC_[i](0, 2) == 0 && jC_[i](1, 0) == 0 &&
              jC_[i](2, 0) == 0 && jc_[i](1) == 0;
    jcb_[i] = jC_[i](1, 1), jsb_[i] = jC_[i](2, 1);
    jturn_[i] = static_cast<unsigned char>(turn_of(jcb_[i], jsb_[i]));
    dturn_[i] = static_cast<unsigned char>(turn_of(l.RP(1, 1), l.RP(2, 1)));
    jprism_[i] = l.prismatic;
    joff_[i] = l.offset;
    armature_(i) = l.Jm * l.G * l.G;
    Fv_(i) = l.B * l.G * l.G + l.damping;
    Fcp_(i) = std::abs(l.G) * l.Tc_pos + l.friction;
    Fcn_(i) = std::abs(l.G) * l.Tc_neg - l.friction;
  }
  const int p = 10 * n_ + n_ * ((terms_.armature ? 1 : 0) + (terms_.viscous ? 1 : 0) + (terms_.coulomb ? 2 : 0));
  if (p > kMaxParams)
    throw std::invalid_argument(d_->source + ": " + std::to_string(p) + " standard parameters; racsim takes up to " +
                                std::to_string(kMaxParams));
  pi_.setZero(p);
  update_inertias();
}

void SerialArm::update_inertias() {
  for (int i = 0; i < n_; ++i) {
    const SerialLink& l = d_->links[static_cast<std::size_t>(i)];
    const double m = mass_(i);
    m_[i] = m;
    h_[i] = m * l.c;
    // Parallel axes: I_O = I_c + m (|c|² 1 − c c^T).
    I_[i] = l.Ic + m * (l.c.squaredNorm() * Matrix3d::Identity() - l.c * l.c.transpose());
    pi_.segment<10>(10 * i) << m, h_[i](0), h_[i](1), h_[i](2), I_[i](0, 0), I_[i](0, 1), I_[i](0, 2), I_[i](1, 1),
        I_[i](1, 2), I_[i](2, 2);
    // About J_i's origin in its axes (B_i = J_i P_i): h' = R h + m p, I' = R I R^T − m [p]×² − [p]×[R h]× − [R h]×[p]×.
    const Vector3d Rh = l.RP * h_[i], pp = l.pP;
    hJ_[i] = Rh + m * pp;
    IJ_[i] = l.RP * I_[i] * l.RP.transpose() - m * (pp * pp.transpose() - pp.squaredNorm() * Matrix3d::Identity()) -
             (Rh * pp.transpose() + pp * Rh.transpose()) + 2 * pp.dot(Rh) * Matrix3d::Identity();
  }
  int k = 10 * n_;
  if (terms_.armature) pi_.segment(k, n_) = armature_, k += n_;
  if (terms_.viscous) pi_.segment(k, n_) = Fv_, k += n_;
  if (terms_.coulomb) {
    pi_.segment(k, n_) = Fcp_, k += n_;
    pi_.segment(k, n_) = Fcn_;
  }
}

void SerialArm::frames(const JVec& q, Frames& f) const { frames_n<0>(q.data(), f); }

void SerialArm::channels(ChannelList& c) const {
  c.push_back({"plant/m", "kg", "link masses (after events)", n_, mass_.data(), {}});
  if (!tool_) return;
  // Labelled columns: x, y, z are not joints (an arm of three joints must not put them on `joint`).
  c.push_back({"plant/tool_p", "m", "tool frame's origin in the base (plant.tool)", 3, tool_log_, {"x", "y", "z"}});
  c.push_back({"plant/tool_R", "1", "tool frame's axes in the base, row-major (R11, R12, ..., R33)", 9, tool_log_ + 3,
               {"R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33"}});
  if (n_ >= 6)
    c.push_back({"plant/sigma_min", "1",
                 "smallest singular value of the tool's Jacobian (6 rows: m and rad mixed, lengths in m)", 1,
                 tool_log_ + 12, {}});
  else
    c.push_back({"plant/sigma_min", "m", "smallest singular value of the position rows of the tool's Jacobian", 1,
                 tool_log_ + 12, {}});
  if (!env_) return;
  c.push_back({"plant/contact_force", "",
               "the environment's wrench on the tool at its origin, base coordinates (f; n), n = 0 (point contact)", 6,
               contact_log_, {"fx [N]", "fy [N]", "fz [N]", "nx [N*m]", "ny [N*m]", "nz [N*m]"}});
  c.push_back({"plant/penetration", "m", "the tool's penetration into the surface (negative above it)", 1,
               contact_log_ + 6, {}});
  c.push_back({"plant/in_contact", "1", "1 while the contact pushes, else 0", 1, contact_log_ + 7, {}});
}

void SerialArm::set_tool(const ToolFrame& tool) {
  if (tool.link < 0 || tool.link >= n_)
    throw std::out_of_range(d_->source + ": a tool frame on link index " + std::to_string(tool.link) +
                            "; the arm's links are 0 to " + std::to_string(n_ - 1));
  tool_ = tool;
}

void SerialArm::refresh_logged(const State& x) const {
  if (!tool_) return;
  if (env_) {
    Vector6d w;
    const Contact c = contact(x, &w);
    for (int k = 0; k < 6; ++k) contact_log_[k] = w(k);
    contact_log_[6] = c.penetration;
    contact_log_[7] = c.active ? 1.0 : 0.0;
  }
  const JVec q = x.head(n_);
  Jacobian J;
  Pose pose;
  jacobian(*this, q, *tool_, J, &pose);
  for (int r = 0; r < 3; ++r) {
    tool_log_[r] = pose.p(r);
    for (int k = 0; k < 3; ++k) tool_log_[3 + 3 * r + k] = pose.R(r, k);
  }
  tool_log_[12] = sigma_min(J, n_ >= 6 ? JacobianRows::all : JacobianRows::linear);
}

void SerialArm::set_environment(const PlaneEnvironment& env) {
  if (!tool_) throw std::invalid_argument(d_->source + ": an environment needs a tool frame (plant.tool)");
  env_ = env;
}

// The tool at x: its Jacobian, pose and velocity J_v q' (base coordinates).
void SerialArm::tool_motion(const State& x, Jacobian& J, Pose& pose, Vector3d& v) const {
  const JVec q = x.head(n_), qd = x.segment(n_, n_);
  jacobian(*this, q, *tool_, J, &pose);
  v = J.topRows<3>() * qd;
}

// The contact in base coordinates at x: the tool's pose and velocity, the plane's law.
Contact SerialArm::contact(const State& x, Vector6d* wrench, Matrix3d* R, Vector3d* p) const {
  Jacobian J;
  Pose pose;
  Vector3d v;
  tool_motion(x, J, pose, v);
  const Contact c = env_->contact(pose.p, v);
  if (wrench) {
    wrench->head<3>() = c.force;
    wrench->tail<3>().setZero();
  }
  if (R) *R = pose.R;
  if (p) *p = pose.p;
  return c;
}

double SerialArm::contact_switching(const State& x) const {
  Jacobian J;
  Pose pose;
  Vector3d v;
  tool_motion(x, J, pose, v);
  return env_->switching(pose.p, v);
}

void SerialArm::contact_torque(const State& x, JVec& tau) const {
  Jacobian J;
  Pose pose;
  Vector3d v;
  tool_motion(x, J, pose, v);
  const Contact c = env_->contact(pose.p, v, contact_mode_);
  tau = J.topRows<3>().transpose() * c.force;  // the moment part of the wrench is 0 (a point contact)
}

// M q'' + C q' + g + f + d = u + Jᵀ F_e: the contact's joint torque joins the held input (it does
// not depend on u, so input_response stays exact).
SerialArm::State SerialArm::derivatives_in_contact(double t, const State& x, const JVec& u) const {
  JVec ue(n_);
  contact_torque(x, ue);
  ue += u;
  return with_joint_count(n_, [&](auto N) { return this->template derivatives_n<decltype(N)::value>(t, x, ue); });
}

void SerialArm::body_poses(const JVec& q, Matrix3d* R, Vector3d* p) const {
  Frames f;
  frames_n<0>(q.data(), f);
  for (int i = 0; i < n_; ++i) R[i] = f.R[i], p[i] = f.p[i];
}

template <int N>
[[gnu::always_inline]] inline void SerialArm::frames_n(const double* q, Frames& f) const {
  const int n = N > 0 ? N : n_;
  for (int i = 0; i < n; ++i) {
    const SerialLink& l = d_->links[static_cast<std::size_t>(i)];
    const double x = q[i] + l.offset;
    if (dh_[i]) {  // standard DH: Rz(x) Tz(d) Tx(a) Rx(α) written out
      const double c = std::cos(x), s = std::sin(x), ca = l.RP(1, 1), sa = l.RP(2, 1);
      f.R[i] << c, -s * ca, s * sa, s, c * ca, -c * sa, 0, sa, ca;
      f.p[i] << l.pP(0) * c, l.pP(0) * s, l.pP(2);
      f.dh[i] = true, f.turn[i] = static_cast<Turn>(dturn_[i]), f.c[i] = c, f.s[i] = s, f.ca[i] = ca, f.sa[i] = sa;
    } else if (l.prismatic) {
      f.R[i] = l.RA * l.RP;
      f.p[i] = l.pA + l.RA * (l.pP + x * Vector3d::UnitZ());
    } else {
      const double c = std::cos(x), s = std::sin(x);
      Matrix3d RAz;  // RA Rz(x): the columns of RA turned about its third
      RAz.col(0) = c * l.RA.col(0) + s * l.RA.col(1);
      RAz.col(1) = c * l.RA.col(1) - s * l.RA.col(0);
      RAz.col(2) = l.RA.col(2);
      f.R[i] = RAz * l.RP;
      f.p[i] = l.pA + RAz * l.pP;
    }
  }
}

void SerialArm::recursion(const Frames& fr, const JVec& qd, const JVec& v, const JVec& a, bool gravity,
                          JVec& tau) const {
  Motion vel, velr, accr;  // of the parent, in its coordinates
  if (gravity) accr.v = Vector3d(0, 0, d_->g0);  // the base accelerates up: gravity on every link
  Force F[kMaxJoints];
  for (int i = 0; i < n_; ++i) {
    const Motion S = twist_of(S_, i);
    outward(fr.R[i], fr.p[i], S, qd(i), v(i), a(i), vel, velr, accr);
    // F = I a_r + ½ [v x* I v_r + I (v x v_r) + v_r x* I v]  (Christoffel-consistent)
    const Force Ivr = inertia_times(m_[i], h_[i], I_[i], velr), Iv = inertia_times(m_[i], h_[i], I_[i], vel);
    Force Fi = inertia_times(m_[i], h_[i], I_[i], accr + cross(vel, velr) * 0.5);
    const Force c1 = cross_star(vel, Ivr), c2 = cross_star(velr, Iv);
    Fi.n += 0.5 * (c1.n + c2.n);
    Fi.f += 0.5 * (c1.f + c2.f);
    F[i] = Fi;
  }
  tau.resize(n_);
  for (int i = n_ - 1; i >= 0; --i) {
    tau(i) = dot(twist_of(S_, i), F[i]);
    if (i > 0) F[i - 1] += to_parent(fr.R[i], fr.p[i], F[i]);
  }
}

void SerialArm::bias(const Frames& fr, const JVec& qd, JVec& tau) const {
  tau.resize(n_);
  newton_euler_n<0>(fr, qd.data(), nullptr, tau.data());
}

template <int N>
[[gnu::always_inline]] inline void SerialArm::newton_euler_n(const Frames& fr, const double* qd, const double* qdd, double* tau) const {
  const int n = N > 0 ? N : n_;
  Motion vel, acc;
  acc.v = Vector3d(0, 0, d_->g0);
  Force F[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    const Motion S = twist_of(S_, i), Sq = S * qd[i];
    vel = to_child(fr, i, vel) + Sq;
    acc = to_child(fr, i, acc) + cross(vel, Sq);
    if (qdd) acc = acc + S * qdd[i];
    F[i] = inertia_times(m_[i], h_[i], I_[i], acc);
    F[i] += cross_star(vel, inertia_times(m_[i], h_[i], I_[i], vel));
  }
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = dot(twist_of(S_, i), F[i]);
    if (i > 0) F[i - 1] += to_parent(fr, i, F[i]);
  }
}

template <int N>
[[gnu::always_inline]] inline void SerialArm::joint_frames_n(const double* q, JointFrames& f) const {
  const int n = N > 0 ? N : n_;
  for (int i = 0; i < n; ++i) {
    const double x = q[i] + joff_[i];
    f.rx[i] = jrx_[i];
    f.turn[i] = static_cast<Turn>(jturn_[i]);
    if (jprism_[i]) {  // J_i's origin moves along C_i's z
      f.R[i] = jC_[i];
      f.p[i] = jc_[i] + x * jC_[i].col(2);
      continue;
    }
    const double c = std::cos(x), s = std::sin(x);
    f.p[i] = jc_[i];
    if (jrx_[i]) {
      f.c[i] = c, f.s[i] = s, f.cb[i] = jcb_[i], f.sb[i] = jsb_[i];
    } else {  // C_i Rz(x): C_i's first two columns turned about its third
      f.R[i].col(0) = c * jC_[i].col(0) + s * jC_[i].col(1);
      f.R[i].col(1) = c * jC_[i].col(1) - s * jC_[i].col(0);
      f.R[i].col(2) = jC_[i].col(2);
    }
  }
}

// C(q, q') q' + g(q) by Newton–Euler in the joint frames: the joint's twist S is e_z (revolute) or
// (0, e_z) (prismatic), so S q' is one addition, v × S q' two products per 3-vector and S·F one
// component.
template <int N>
[[gnu::always_inline]] inline void SerialArm::joint_bias_n(const JointFrames& f, const double* qd, double* tau) const {
  const int n = N > 0 ? N : n_;
  Motion vel, acc;
  acc.v = Vector3d(0, 0, d_->g0);  // the base accelerates up: gravity on every link
  Force F[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    vel = to_child(f, i, vel);
    acc = to_child(f, i, acc);
    const double w = qd[i];
    if (!jprism_[i]) {  // v += e_z q'; a += (ω × e_z, v × e_z) q'
      vel.w(2) += w;
      acc.w(0) += vel.w(1) * w, acc.w(1) -= vel.w(0) * w;
      acc.v(0) += vel.v(1) * w, acc.v(1) -= vel.v(0) * w;
    } else {  // v += (0, e_z q'); a += (0, ω × e_z q')
      vel.v(2) += w;
      acc.v(0) += vel.w(1) * w, acc.v(1) -= vel.w(0) * w;
    }
    F[i] = inertia_times(m_[i], hJ_[i], IJ_[i], acc);
    F[i] += cross_star(vel, inertia_times(m_[i], hJ_[i], IJ_[i], vel));
  }
  for (int i = n - 1; i > 1; --i) {
    tau[i] = jprism_[i] ? F[i].f(2) : F[i].n(2);
    F[i - 1] += to_parent(f, i, F[i]);
  }
  if (n > 1) {  // the base joint takes one component of its link's force
    tau[1] = jprism_[1] ? F[1].f(2) : F[1].n(2);
    tau[0] = (jprism_[0] ? F[0].f(2) : F[0].n(2)) + parent_component(f, 1, F[1], jprism_[0]);
  } else {
    tau[0] = jprism_[0] ? F[0].f(2) : F[0].n(2);
  }
}

// M(q) with the armatures by the composite-rigid-body algorithm in the joint frames (column-major,
// leading dimension ld): the composite inertia times S is a column of it, S·F one component.
template <int N>
[[gnu::always_inline]] inline void SerialArm::joint_mass_matrix_n(const JointFrames& fr, double* M, int ld) const {
  const int n = N > 0 ? N : n_;
  auto at = [M, ld](int i, int j) -> double& { return M[i + j * ld]; };
  double mc[kMaxJoints];
  Vector3d hc[kMaxJoints];
  Matrix3d Icmp[kMaxJoints];
  for (int i = 0; i < n; ++i) mc[i] = m_[i], hc[i] = hJ_[i], Icmp[i] = IJ_[i];
  for (int i = n - 1; i > 0; --i) carry_composite(fr, i, mc, hc, Icmp);  // the subtrees, tip to base
  for (int i = 0; i < n; ++i) {
    // The composite inertia times S_i: revolute (I e_z, −h × e_z), prismatic (h × e_z, m e_z).
    Force F;
    const Vector3d& h = hc[i];
    if (!jprism_[i]) {
      F.n = Icmp[i].col(2), F.f = Vector3d(-h(1), h(0), 0);
      at(i, i) = F.n(2) + armature_(i);
    } else {
      F.n = Vector3d(h(1), -h(0), 0), F.f = Vector3d(0, 0, mc[i]);
      at(i, i) = mc[i] + armature_(i);
    }
    for (int j = i - 1; j > 0; --j) {
      F = to_parent(fr, j + 1, F);
      at(i, j) = at(j, i) = jprism_[j] ? F.f(2) : F.n(2);
    }
    if (i > 0) at(i, 0) = at(0, i) = parent_component(fr, 1, F, jprism_[0]);  // the base joint's component alone
  }
}

JVec SerialArm::friction(const JVec& v) const {
  JVec f(n_);
  for (int i = 0; i < n_; ++i) f(i) = Fv_(i) * v(i) + (v(i) > 0 ? Fcp_(i) : v(i) < 0 ? Fcn_(i) : 0.0);
  return f;
}

JVec SerialArm::viscous() const { return Fv_; }

JVec SerialArm::slotine_li(const JVec& q, const JVec& qd, const JVec& v, const JVec& a) const {
  Frames fr;
  frames(q, fr);
  JVec tau;
  recursion(fr, qd, v, a, true, tau);
  return tau + armature_.cwiseProduct(a) + friction(v);
}

JVec SerialArm::inverse_dynamics(const JVec& q, const JVec& qd, const JVec& qdd) const {
  return with_joint_count(n_, [&](auto N) { return this->template inverse_dynamics_n<decltype(N)::value>(q, qd, qdd); });
}

// The plain Newton–Euler recursion with q'': with v = q' the Slotine–Li form's symmetrized terms
// are v x* I v (v x v = 0), so this equals slotine_li(q, q', q', q'') (tested) at a third less work.
template <int N>
JVec SerialArm::inverse_dynamics_n(const JVec& q, const JVec& qd, const JVec& qdd) const {
  Frames fr;
  frames_n<N>(q.data(), fr);
  JVec tau(n_);
  newton_euler_n<N>(fr, qd.data(), qdd.data(), tau.data());
  for (int i = 0; i < (N > 0 ? N : n_); ++i)
    tau(i) += armature_(i) * qdd(i) + (Fv_(i) * qd(i) + (qd(i) > 0 ? Fcp_(i) : qd(i) < 0 ? Fcn_(i) : 0.0));
  return tau;
}

JVec SerialArm::gravity_torque(const JVec& q) const {
  Frames fr;
  frames(q, fr);
  const JVec zero = JVec::Zero(n_);
  JVec tau;
  recursion(fr, zero, zero, zero, true, tau);
  return tau;
}

JMat SerialArm::mass_matrix(const JVec& q) const {
  Frames fr;
  frames(q, fr);
  JMat M;
  mass_matrix(fr, M);
  return M;
}

void SerialArm::mass_matrix(const Frames& fr, JMat& M) const {
  M.resize(n_, n_);
  mass_matrix_n<0>(fr, M.data(), n_);
}

template <int N>
[[gnu::always_inline]] inline void SerialArm::mass_matrix_n(const Frames& fr, double* M, int ld) const {
  const int n = N > 0 ? N : n_;
  auto at = [M, ld](int i, int j) -> double& { return M[i + j * ld]; };
  // Composite inertias, tip to base, each in its own body frame.
  double mc[kMaxJoints];
  Vector3d hc[kMaxJoints];
  Matrix3d Icmp[kMaxJoints];
  for (int i = 0; i < n; ++i) mc[i] = m_[i], hc[i] = h_[i], Icmp[i] = I_[i];
  for (int i = n - 1; i > 0; --i) carry_composite(fr, i, mc, hc, Icmp);  // the subtrees, tip to base
  for (int i = 0; i < n; ++i) {
    Force F = inertia_times(mc[i], hc[i], Icmp[i], twist_of(S_, i));
    at(i, i) = dot(twist_of(S_, i), F) + armature_(i);
    for (int j = i - 1; j >= 0; --j) {
      F = to_parent(fr, j + 1, F);
      at(i, j) = at(j, i) = dot(twist_of(S_, j), F);
    }
  }
}

JMat SerialArm::coriolis(const JVec& q, const JVec& qd) const {
  Frames fr;
  frames(q, fr);
  JMat C(n_, n_);
  const JVec zero = JVec::Zero(n_);
  for (int j = 0; j < n_; ++j) {
    JVec e = JVec::Zero(n_), tau;
    e(j) = 1;
    recursion(fr, qd, e, zero, false, tau);
    C.col(j) = tau;
  }
  return C;
}

JVec SerialArm::disturbance(double t) const {
  if (!dist_.sine) return d_const_;
  return d_const_ + d_amp_ * std::sin(dist_.sine->omega * t + dist_.sine->phase);
}

SerialArm::State SerialArm::derivatives(double t, const State& x, const JVec& u) const {
  if (env_) return derivatives_in_contact(t, x, u);  // one branch per call: the free arm's path is unchanged
  return with_joint_count(n_, [&](auto N) { return this->template derivatives_n<decltype(N)::value>(t, x, u); });
}

// The forward dynamics' kernels, compiled twice: for the baseline x86-64 (SSE2) and, chosen at
// run time where the CPU has it, for AVX2 (VEX's three-operand forms: fewer register copies).
// Their operations and their order are the same (-ffp-contract=off: no fused multiply-add, no
// reassociation), so the two give the same bits (tested: SerialArm.Avx2KernelsSameBits).
template <int N>
SerialArm::State SerialArm::derivatives_n(double t, const State& x, const JVec& u) const {
#if RACSIM_SERIAL_AVX2
  if (g_avx2.load(std::memory_order_relaxed)) return derivatives_avx2_n<N>(t, x, u);
#endif
  return derivatives_body<N>(t, x, u);
}

#if RACSIM_SERIAL_AVX2
template <int N>
[[gnu::target("avx2")]] SerialArm::State SerialArm::derivatives_avx2_n(double t, const State& x,
                                                                      const JVec& u) const {
  return derivatives_body<N>(t, x, u);
}
#endif

template <int N>
[[gnu::always_inline]] inline SerialArm::State SerialArm::derivatives_body(double t, const State& x,
                                                                          const JVec& u) const {
  const int n = N > 0 ? N : n_;
  double q[kMaxJoints], qd[kMaxJoints], b[kMaxJoints], rhs[kMaxJoints], qdd[kMaxJoints];
  for (int i = 0; i < n; ++i) q[i] = x(i), qd[i] = x(n + i);
  JointFrames fr;
  joint_frames_n<N>(q, fr);
  // Bias: C q' + g + f(q'); then M q'' = u − d − bias by M = L D L^T.
  joint_bias_n<N>(fr, qd, b);
  const double sine = dist_.sine ? std::sin(dist_.sine->omega * t + dist_.sine->phase) : 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = dist_.sine ? d_const_(i) + d_amp_(i) * sine : d_const_(i);
    const double f = Fv_(i) * qd[i] + (qd[i] > 0 ? Fcp_(i) : qd[i] < 0 ? Fcn_(i) : 0.0);
    rhs[i] = u(i) - d - b[i] - f;
  }
  joint_mass_matrix_n<N>(fr, last_.L.data(), kMaxJoints);  // M's factor at q is kept, for input_response
  ldl_solve<N>(last_.L.data(), kMaxJoints, n, rhs, qdd, last_.inv);
  State out(2 * n);
  for (int i = 0; i < n; ++i) out(i) = qd[i], out(n + i) = qdd[i];
  last_.q = x.head(n);
  last_.valid = true;
  return out;
}

void SerialArm::input_response(const State& x, const JVec& du, State& dk) const {
  const JVec q = x.head(n_);
  if (!last_.valid || !(last_.q.array() == q.array()).all()) {  // the factor is not at x: compute it
    JointFrames fr;
    joint_frames_n<0>(q.data(), fr);
    joint_mass_matrix_n<0>(fr, last_.L.data(), kMaxJoints);
    double unused[kMaxJoints];
    ldl_solve<0>(last_.L.data(), kMaxJoints, n_, du.data(), unused, last_.inv);
    last_.q = q;
    last_.valid = true;
  }
  // M⁻¹ du with the factor (M = L D L^T: L below the diagonal, D⁻¹ in inv).
  double y[kMaxJoints];
  ldl_substitute<0>(last_.L.data(), kMaxJoints, n_, last_.inv, du.data(), y);
  for (int i = 0; i < n_; ++i) dk(n_ + i) += y[i];
}

double SerialArm::energy(const JVec& q, const JVec& qd) const {
  Frames fr;
  frames(q, fr);
  Motion vel;
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  double kinetic = 0, potential = 0;
  for (int i = 0; i < n_; ++i) {
    vel = to_child(fr.R[i], fr.p[i], vel) + twist_of(S_, i) * qd(i);
    kinetic += 0.5 * dot(vel, inertia_times(m_[i], h_[i], I_[i], vel)) + 0.5 * armature_(i) * qd(i) * qd(i);
    p = p + R * fr.p[i];
    R = R * fr.R[i];
    potential += d_->g0 * (m_[i] * p(2) + (R * h_[i])(2));
  }
  return kinetic + potential;
}

void SerialArm::regressor(const JVec& q, const JVec& qd_in, const JVec& v, const JVec& a_in, const JVec& fv,
                          RegressorMat& Y, const ModelTerms& terms, const int* columns, int width) const {
  Frames fr;
  frames(q, fr);
  const int p = parameter_count();
  Y.setZero(n_, columns ? width : p);
  // Entry (j, c) of the standard regressor, into its column of Y (or nowhere).
  const auto put = [&Y, columns](int j, int c, double x) {
    if (!columns) {
      Y(j, c) = x;
    } else if (columns[c] >= 0) {
      Y(j, columns[c]) = x;
    }
  };
  // Leaving out M a: a = 0; leaving out C(q, q') v: the velocity products of q' (q' = 0 there).
  const JVec zero = JVec::Zero(n_);
  const JVec& qd = terms.coriolis ? qd_in : zero;
  const JVec& a = terms.inertia ? a_in : zero;
  Motion vel, velr, accr;
  if (terms.gravity) accr.v = Vector3d(0, 0, d_->g0);
  // Every earlier joint's twist in the current body frame.
  Motion axes[kMaxJoints];
  for (int k = 0; k < n_; ++k) {
    const Motion S = twist_of(S_, k);
    // The two-velocity outward step (outward()), by the frames' own rotations (a DH link's two
    // plane rotations, a quarter turn a swap with signs).
    const Motion Sq = S * qd(k);
    vel = to_child(fr, k, vel) + Sq;
    velr = to_child(fr, k, velr) + S * v(k);
    accr = to_child(fr, k, accr) + S * a(k) + cross(velr, Sq);
    for (int j = 0; j < k; ++j) axes[j] = to_child(fr, k, axes[j]);
    axes[k] = S;
    // Link k's wrench per parameter, Φ_c = K_c(ã) + ½ [v x* K_c(v_r) + v_r x* K_c(v)], ã = a_r + ½ v x v_r,
    // K_c the c-th column of π -> I(π) x, written out per group with [a]x[b]x = b a^T − (a·b) 1:
    //   m:  n = 0, f = ã_v + ½ (w x v_r + w_r x v)
    //   h:  n = (−[ã_v]x + ½ (w v_r^T − v_r w^T + w_r v^T − v w_r^T)) e,
    //       f = ([ã_w]x + ½ (w_r w^T + w w_r^T) − (w·w_r) 1) e
    //   I:  n = L(ã_w) + ½ ([w]x L(w_r) + [w_r]x L(w)), f = 0   (L(ω) c = I(c) ω)
    // Joint j's entries are the twist's products with them: S_j·Φ = a_v·f + a_w·n. For I,
    // L(o)^T x = (x0 o0, x0 o1 + x1 o0, x0 o2 + x2 o0, x1 o1, x1 o2 + x2 o1, x2 o2) =: ℓ(o, x) and
    // [w]x^T a_w = a_w x w, so the row is ℓ(ã_w, a_w) + ½ (ℓ(w_r, a_w x w) + ℓ(w, a_w x w_r)).
    const Motion at = accr + cross(vel, velr) * 0.5;
    const Vector3d &w = vel.w, &vv = vel.v, &wr = velr.w, &vr = velr.v;
    const Vector3d fm = add(at.v, scaled(add(crossv(w, vr), crossv(wr, vv)), 0.5));
    Matrix3d Nh, Fh;  // as in the comment above, entry by entry
    const double wwr = w(0) * wr(0) + w(1) * wr(1) + w(2) * wr(2);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        Nh(r, c) = 0.5 * (w(r) * vr(c) - vr(r) * w(c) + wr(r) * vv(c) - vv(r) * wr(c));
        Fh(r, c) = 0.5 * (wr(r) * w(c) + w(r) * wr(c)) - (r == c ? wwr : 0.0);
      }
    // −[ã_v]x and [ã_w]x.
    Nh(0, 1) += at.v(2), Nh(0, 2) -= at.v(1), Nh(1, 0) -= at.v(2), Nh(1, 2) += at.v(0), Nh(2, 0) += at.v(1),
        Nh(2, 1) -= at.v(0);
    Fh(0, 1) -= at.w(2), Fh(0, 2) += at.w(1), Fh(1, 0) += at.w(2), Fh(1, 2) -= at.w(0), Fh(2, 0) -= at.w(1),
        Fh(2, 1) += at.w(0);
    auto ell = [](const Vector3d& o, const Vector3d& x, double* out) {
      out[0] = x(0) * o(0), out[1] = x(0) * o(1) + x(1) * o(0), out[2] = x(0) * o(2) + x(2) * o(0);
      out[3] = x(1) * o(1), out[4] = x(1) * o(2) + x(2) * o(1), out[5] = x(2) * o(2);
    };
    for (int j = 0; j <= k; ++j) {
      const Vector3d& aw = axes[j].w;
      const Vector3d& av = axes[j].v;
      put(j, 10 * k, av(0) * fm(0) + av(1) * fm(1) + av(2) * fm(2));
      const Vector3d yh = add(mul_t(Nh, aw), mul_t(Fh, av));
      for (int c = 0; c < 3; ++c) put(j, 10 * k + 1 + c, yh(c));
      double l0[6], l1[6], l2[6];
      ell(at.w, aw, l0), ell(wr, crossv(aw, w), l1), ell(w, crossv(aw, wr), l2);
      for (int c = 0; c < 6; ++c) put(j, 10 * k + 4 + c, l0[c] + 0.5 * (l1[c] + l2[c]));
    }
  }
  int col = 10 * n_;
  if (terms_.armature) {
    for (int j = 0; j < n_; ++j) put(j, col + j, a(j));
    col += n_;
  }
  if (!terms.friction) return;
  if (terms_.viscous) {
    for (int j = 0; j < n_; ++j) put(j, col + j, fv(j));
    col += n_;
  }
  if (terms_.coulomb) {
    for (int j = 0; j < n_; ++j) {
      put(j, col + j, fv(j) > 0 ? 1.0 : 0.0);
      put(j, col + n_ + j, fv(j) < 0 ? 1.0 : 0.0);
    }
  }
}

std::vector<std::string> SerialArm::parameter_names() const {
  std::vector<std::string> out;
  const char* link_params[] = {"m [kg]", "mcx [kg*m]", "mcy [kg*m]", "mcz [kg*m]", "Ixx [kg*m^2]",
                               "Ixy [kg*m^2]", "Ixz [kg*m^2]", "Iyy [kg*m^2]", "Iyz [kg*m^2]", "Izz [kg*m^2]"};
  for (const auto& l : d_->links)
    for (const char* p : link_params) out.push_back(l.name + "." + p);
  auto per_joint = [&](const char* what, const char* rev, const char* pri) {
    for (const auto& l : d_->links) out.push_back(l.joint + "." + what + " [" + (l.prismatic ? pri : rev) + "]");
  };
  if (terms_.armature) per_joint("J", "kg*m^2", "kg");
  if (terms_.viscous) per_joint("Fv", "N*m*s/rad", "N*s/m");
  if (terms_.coulomb) {
    per_joint("Fc+", "N*m", "N");
    per_joint("Fc-", "N*m", "N");
  }
  return out;
}

std::vector<std::string> SerialArm::event_parameters() const {
  std::vector<std::string> out;
  for (const auto& l : d_->links) out.push_back(l.name + ".m");
  return out;
}

void SerialArm::apply(const std::string& name, ParamOp op, double value) {
  for (int i = 0; i < n_; ++i)
    if (name == d_->links[static_cast<std::size_t>(i)].name + ".m") {
      apply_op(mass_(i), op, value);
      update_inertias();
      return;
    }
  throw std::invalid_argument("unknown plant parameter for an event: " + name);
}

}  // namespace racsim::model
