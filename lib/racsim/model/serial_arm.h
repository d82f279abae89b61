#pragma once
// A serial arm of n joints (revolute or prismatic) and its rigid-body dynamics
// by the recursive algorithms (SPEC 9):
//
//   M(q) q'' + C(q, q') q' + g(q) + f(q') + d(t) = u
//
// Each link i has a body frame B_i (its DH frame, or its URDF link frame):
//   B_i = B_{i−1} · A_i · Z_i(q_i + offset_i) · P_i
// with A_i and P_i fixed transforms and Z_i a rotation about (revolute) or a
// translation along (prismatic) the z axis of the joint frame. Standard DH:
// A_i = I (the base pose for i = 1), P_i = Tz(d_i) Tx(a_i) Rx(α_i); Craig's
// modified DH: A_i = Rx(α_{i−1}) Tx(a_{i−1}), P_i = Tz(d_i); URDF: A_i = the
// joint origin (aligning its axis with z), P_i = the alignment undone. Gravity
// acts along −z of the world frame B_0 with magnitude g0.
//
// Algorithms, on spatial vectors in body coordinates (motion (ω, v at the
// frame origin), force (n, f)):
//   - the Slotine–Li form τ = M(q) a + C(q, q') v + g(q) + f(v) by the modified
//     Newton–Euler recursion with two velocity arguments (v_i from q', v_ri from
//     v, a_ri from a): a_ri = X a_r(i−1) + S_i a_i + v_ri × S_i q'_i and, per
//     body, F_i = I_i a_ri + ½[v_i ×* I_i v_ri + I_i (v_i × v_ri) + v_ri ×* I_i v_i],
//     whose C is the Christoffel-consistent one (M' − 2C skew, C(q, x) y = C(q, y) x);
//     with v = q', a = q'' it is the Newton–Euler inverse dynamics;
//   - M(q) by the composite-rigid-body algorithm; the forward dynamics
//     q'' = M⁻¹ (u − d − τ(q, q', q', 0)) by M = L D Lᵀ, Cholesky's factorization without
//     square roots (see docs/serial.md for why CRBA + Cholesky rather than ABA); its kernels
//     work in the joint frames (the body frame before P_i, z along the joint's axis);
//   - the regressor Y with τ = Y π over the standard parameters π: per link
//     (m, m cx, m cy, m cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz), the inertia about the
//     body frame's origin in its axes; then per joint, for the drive terms the
//     description turns on, the armature J = Jm G², the viscous Fv = B G² +
//     damping, and the Coulomb levels Fc+ = |G| Tc+ + friction, Fc− = |G| Tc− −
//     friction (applied when the velocity is > 0, < 0).
// Nothing allocates on the heap for any n ≤ kMaxJoints.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "racsim/core/channel.h"
#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"
#include "racsim/model/environment.h"
#include "racsim/model/plant_config.h"
#include "racsim/model/regressor.h"

namespace racsim::model {

/// One joint and the link it moves, as read from a DH table or a URDF file.
struct SerialLink {
  std::string joint = "joint";  ///< joint name (URDF), or "joint<i>"
  std::string name = "link";    ///< link name: events name it ("<name>.m")
  bool prismatic = false;
  Eigen::Matrix3d RA = Eigen::Matrix3d::Identity();  ///< A_i: parent body frame -> joint frame
  Eigen::Vector3d pA = Eigen::Vector3d::Zero();
  Eigen::Matrix3d RP = Eigen::Matrix3d::Identity();  ///< P_i: joint frame (moved) -> body frame
  Eigen::Vector3d pP = Eigen::Vector3d::Zero();
  double offset = 0;  ///< rad (m): the joint's zero
  double m = 0;                                        ///< kg
  Eigen::Vector3d c = Eigen::Vector3d::Zero();         ///< m, centre of mass in the body frame
  Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();        ///< kg m², inertia about the centre of mass, body axes
  // Drive at the motor (SPEC 9): rotor inertia, gear ratio, viscous and Coulomb friction.
  double Jm = 0, G = 1, B = 0, Tc_pos = 0, Tc_neg = 0;
  // Link side (URDF <dynamics damping friction>).
  double damping = 0, friction = 0;
  std::optional<double> lower, upper, velocity, effort;  ///< limits, when given
};

/// Which parts of the dynamics a regressor evaluates (a compensator that leaves some out):
/// M a (inertia, with the armature), C(q, q') v (Coriolis and centripetal), g(q), f(v).
struct ModelTerms {
  bool inertia = true, coriolis = true, gravity = true, friction = true;
  bool all() const { return inertia && coriolis && gravity && friction; }
};

/// Which drive columns the standard parameter vector carries after the links' 10.
struct DriveTerms {
  bool armature = false, viscous = false, coulomb = false;
};

/// A whole arm: where it came from, gravity, its links base to tip.
struct SerialDescription {
  std::string source;  ///< for messages: the URDF file or "plant.dh"
  double g0 = 9.81;    ///< m/s², along −z of the world frame
  std::vector<SerialLink> links;
  int dof() const { return static_cast<int>(links.size()); }
  /// The drive terms any link has (reflected: a flexible arm adds armature and viscous).
  DriveTerms drive_terms() const;
};

struct Pose;  // model/kinematics.h

/// A frame fixed on one link of the arm (model/kinematics.h): its pose in that link's body frame.
struct ToolFrame {
  int link = 0;                                     ///< the link's index, 0 to dof() − 1
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< the tool's axes in the link's body frame
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< the tool's origin in the link's body frame, m
};

class SerialArm {
 public:
  static constexpr int kDof = Eigen::Dynamic;
  using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxJoints, 1>;  ///< (q, q')

  /// `terms`: the drive columns of the regressor (the description's own if not given).
  explicit SerialArm(std::shared_ptr<const SerialDescription> d, const DisturbanceConfig& dist = {},
                     std::optional<DriveTerms> terms = std::nullopt);

  int dof() const { return n_; }
  const SerialDescription& description() const { return *d_; }

  /// State derivative under the held input u.
  State derivatives(double t, const State& x, const JVec& u) const;
  /// Whether derivatives() runs its kernels compiled for AVX2, chosen at run time where the CPU
  /// has it; they give the same bits as the baseline x86-64 ones (no fused multiply-add, the same
  /// order of operations). set_avx2(false) makes every arm use the baseline ones (tests and
  /// benchmarks compare the two; process-wide, set it before runs start); set_avx2(true) turns
  /// them back on where the CPU has AVX2.
  static bool avx2();
  static void set_avx2(bool on);
  /// The derivative is affine in u: dk += (0, M(q)⁻¹ du), the change of f(t, x, u) for an input
  /// change du (with the factor of M kept from the last derivatives() at this x).
  static constexpr bool kInputAffine = true;
  void input_response(const State& x, const JVec& du, State& dk) const;

  /// τ = M(q) q'' + C(q, q') q' + g(q) + f(q'): the torque that produces q''.
  JVec inverse_dynamics(const JVec& q, const JVec& qd, const JVec& qdd) const;
  /// M(q) a + C(q, q') v + g(q) + f(v), C the Christoffel-consistent matrix.
  JVec slotine_li(const JVec& q, const JVec& qd, const JVec& v, const JVec& a) const;
  JMat mass_matrix(const JVec& q) const;
  /// C(q, q') column by column from the Slotine–Li form.
  JMat coriolis(const JVec& q, const JVec& qd) const;
  /// g(q) = ∂V/∂q, the torque that holds the arm still.
  JVec gravity_torque(const JVec& q) const;
  /// The friction torque at joint velocities v (viscous and Coulomb, link side).
  JVec friction(const JVec& v) const;
  /// Viscous coefficients per joint, link side (Fv = B G² + damping).
  JVec viscous() const;
  /// Kinetic (rotor inertias included) plus potential energy, J.
  double energy(const JVec& q, const JVec& qd) const;
  /// d(t) per joint.
  JVec disturbance(double t) const;

  /// The pose of every body frame B_i in its parent's B_{i−1} at q, the frames the dynamics use
  /// (B_0 the world frame; the base pose is in link 1's): R[i] holds B_i's axes and p[i] its
  /// origin in B_{i−1}'s coordinates, for i < dof(). For the kinematics (model/kinematics.h).
  void body_poses(const JVec& q, Eigen::Matrix3d* R, Eigen::Vector3d* p) const;
  /// Joint i's unit twist in its body frame B_i: (angular velocity; velocity of B_i's origin) per
  /// unit q'_i — (axis; axis × r) for a revolute joint, (0; axis) for a prismatic one.
  Eigen::Matrix<double, 6, 1> joint_twist(int i) const { return S_.col(i); }

  /// The standard parameter vector π (as the events leave it), and its names with units.
  const ParamVec& parameters() const { return pi_; }
  int parameter_count() const { return static_cast<int>(pi_.size()); }
  std::vector<std::string> parameter_names() const;
  const DriveTerms& drive_terms() const { return terms_; }

  /// Y (n x p) with Y π = M a + C(q, q') v + g + f(fv): the friction columns at velocities fv;
  /// `terms` leaves parts out (their columns' share is then 0). With `columns` (p entries),
  /// Y holds only the columns it maps (standard column c as Y's column columns[c], dropped for
  /// -1) in `width` columns: a subset gathered without the whole matrix (the base regressor).
  void regressor(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, const JVec& fv, RegressorMat& Y,
                 const ModelTerms& terms = {}, const int* columns = nullptr, int width = 0) const;

  /// Names an event may change: "<link>.m" for every link.
  std::vector<std::string> event_parameters() const;
  /// Event on "<link>.m": the mass changes, the centre of mass and the inertia about it stay
  /// (a payload lumped at the centre of mass).
  void apply(const std::string& name, ParamOp op, double value);
  /// Its logged quantities: the link masses after the events; with a tool (set_tool), the tool's
  /// pose and the smallest singular value of its Jacobian, which refresh_logged fills.
  void channels(ChannelList& c) const;
  /// A tool frame whose pose and sigma_min the run logs (plant.tool).
  void set_tool(const ToolFrame& tool);
  /// The tool frame set, if any (the task-space laws act at it).
  const std::optional<ToolFrame>& tool() const { return tool_; }
  /// The logged tool quantities at the state x (before a log row; nothing without a tool).
  void refresh_logged(const State& x) const;

  /// A surface the tool touches (model/environment.h, docs/contact.md; set_tool first): from then
  /// on derivatives() solves M q'' + C q' + g + f + d = u + Jᵀ (f; n), the contact's wrench at the
  /// tool's origin. Without one, derivatives() is the free arm's, bit for bit.
  void set_environment(const PlaneEnvironment& env);
  bool has_environment() const { return env_.has_value(); }
  const PlaneEnvironment& environment() const { return *env_; }
  /// The contact's switching function at x (m; > 0 free, ≤ 0 in contact), for the integrator's
  /// event location (sim/integrator.h).
  double contact_switching(const State& x) const;
  /// The contact at x; `wrench` (f; n) on the tool at its origin in base coordinates (n = 0: a
  /// point contact), `R` the tool's axes in the base, `p` its origin.
  Contact contact(const State& x, Vector6d* wrench = nullptr, Eigen::Matrix3d* R = nullptr,
                  Eigen::Vector3d* p = nullptr) const;
  /// τ_ext = Jᵀ (f; n) at x, n entries (in the mode held by hold_contact).
  void contact_torque(const State& x, JVec& tau) const;
  /// The side derivatives() holds between the integrator's located crossings (sim/integrator.h):
  /// ContactMode::law (the default) evaluates the unilateral law itself.
  void hold_contact(ContactMode m) const { contact_mode_ = m; }

 private:
  struct Frames;
  void frames(const JVec& q, Frames& f) const;
  // The recursion of the Slotine–Li form on the links only (no drive terms): τ for body
  // velocities from qd, reference velocities from v, reference accelerations from a.
  void recursion(const Frames& f, const JVec& qd, const JVec& v, const JVec& a, bool gravity, JVec& tau) const;
  // The plain Newton–Euler recursion (v = q'): C(q, q') q' + g(q) with a = 0, the bias of the forward dynamics.
  void bias(const Frames& f, const JVec& qd, JVec& tau) const;
  void mass_matrix(const Frames& f, JMat& M) const;
  // The kernels, for a joint count N fixed at compile time (0: n_ at run time). newton_euler_n:
  // τ = M q'' + C q' + g on the links (qdd null: q'' = 0, the bias); mass_matrix_n: M with the
  // armatures, column-major with leading dimension ld.
  template <int N> void frames_n(const double* q, Frames& f) const;
  template <int N> void newton_euler_n(const Frames& f, const double* qd, const double* qdd, double* tau) const;
  template <int N> void mass_matrix_n(const Frames& f, double* M, int ld) const;
  template <int N> State derivatives_n(double t, const State& x, const JVec& u) const;
  State derivatives_in_contact(double t, const State& x, const JVec& u) const;
  // The tool at x: its Jacobian (model/kinematics.h's Jacobian), pose and velocity J_v q'.
  void tool_motion(const State& x, Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>& J, Pose& pose,
                   Eigen::Vector3d& v) const;
  template <int N> State derivatives_body(double t, const State& x, const JVec& u) const;
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
  // derivatives_body compiled for AVX2 (dispatched at run time; model/serial_arm.cpp).
  template <int N> [[gnu::target("avx2")]] State derivatives_avx2_n(double t, const State& x, const JVec& u) const;
#endif
  template <int N> JVec inverse_dynamics_n(const JVec& q, const JVec& qd, const JVec& qdd) const;
  void update_inertias();
  // The forward dynamics' kernels in the joint frames (J_i: link i's frame before P_i, z along the
  // joint's axis; model/serial_arm.cpp): the poses J_{i−1} -> J_i, the bias C q' + g, and M.
  struct JointFrames;
  template <int N> void joint_frames_n(const double* q, JointFrames& f) const;
  template <int N> void joint_bias_n(const JointFrames& f, const double* qd, double* tau) const;
  template <int N> void joint_mass_matrix_n(const JointFrames& f, double* M, int ld) const;

  std::shared_ptr<const SerialDescription> d_;
  int n_;
  DriveTerms terms_;
  DisturbanceConfig dist_;
  JVec d_const_, d_amp_;
  // Per link: the joint's twist in its body frame, and the spatial inertia about the body origin.
  Eigen::Matrix<double, 6, kMaxJoints> S_;
  bool dh_[kMaxJoints] = {};  // the link's transform is a standard DH row (a cheaper frames())
  unsigned char dturn_[kMaxJoints] = {};  // where dh_: Rx(α)'s kind (a quarter or half turn, or another)
  double m_[kMaxJoints] = {};
  Eigen::Vector3d h_[kMaxJoints];
  Eigen::Matrix3d I_[kMaxJoints];
  JVec mass_;  // logged
  // Per link, for the joint-frame kernels: J_{i−1} -> J_i's constant rotation C and offset c, C
  // as Rx(β) (rx: cos β, sin β), the joint's kind and zero; the link's h and I about J_i's origin.
  Eigen::Matrix3d jC_[kMaxJoints];
  Eigen::Vector3d jc_[kMaxJoints], hJ_[kMaxJoints];
  Eigen::Matrix3d IJ_[kMaxJoints];
  bool jrx_[kMaxJoints] = {}, jprism_[kMaxJoints] = {};
  // Rx(β)'s kind where rx: a quarter or half turn (a permutation with signs) or another.
  unsigned char jturn_[kMaxJoints] = {};
  double jcb_[kMaxJoints] = {}, jsb_[kMaxJoints] = {}, joff_[kMaxJoints] = {};
  // The factor M = L D L^T at the last configuration derivatives() saw (a cache: not thread-safe).
  struct Factor {
    JVec q;
    Eigen::Matrix<double, kMaxJoints, kMaxJoints> L;  // the leading n x n block
    double inv[kMaxJoints] = {};                      // 1 / D(i, i)
    bool valid = false;
  };
  mutable Factor last_;
  JVec armature_, Fv_, Fcp_, Fcn_;  // link side, per joint
  ParamVec pi_;
  std::optional<ToolFrame> tool_;
  mutable double tool_log_[13] = {};  // logged: the tool's origin (3), axes row-major (9), sigma_min
  std::optional<PlaneEnvironment> env_;
  mutable ContactMode contact_mode_ = ContactMode::law;  // the side held inside a step (a cache: not thread-safe)
  mutable double contact_log_[8] = {};  // logged: the contact wrench (6), penetration, in contact (1/0)
};

}  // namespace racsim::model
