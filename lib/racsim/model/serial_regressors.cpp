#include "racsim/model/serial_regressors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <mutex>
#include <stdexcept>

#include <Eigen/Householder>

#include "racsim/core/strings.h"

namespace racsim::model {

namespace {

// A fixed, portable stream of uniform numbers in [lo, hi) (splitmix64): the base set is
// the same on every machine and compiler.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : s_(seed) {}
  double operator()(double lo, double hi) {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t s_;
};

struct State4 {
  JVec q, qd, v, a;
};

State4 random_state(Uniform& u, int n) {
  State4 s{JVec(n), JVec(n), JVec(n), JVec(n)};
  for (int i = 0; i < n; ++i) {
    s.q(i) = u(-M_PI, M_PI);
    s.qd(i) = u(-2, 2);
    s.v(i) = u(-2, 2);
    s.a(i) = u(-5, 5);
  }
  return s;
}

int samples_for(int n, int p) { return std::max(30, (3 * p + n - 1) / n); }

// Householder QR with column pivoting, A P = Q R (R returned, P as the original index of each
// column). The pivot is the column of largest remaining norm; columns whose norms agree to
// kTie (relative) are tied and the first in π's order wins. A library's pivoting breaks such
// ties (the PUMA's has many: equal inertia columns of symmetric links) by round-off, so the
// last bit of one regressor entry could change which columns are kept.
constexpr double kTie = 1e-9;

Eigen::MatrixXd pivoted_qr(Eigen::MatrixXd A, std::vector<int>& perm) {
  const Eigen::Index m = A.rows(), p = A.cols(), steps = std::min(m, p);
  perm.resize(static_cast<std::size_t>(p));
  for (Eigen::Index j = 0; j < p; ++j) perm[static_cast<std::size_t>(j)] = static_cast<int>(j);
  Eigen::VectorXd norms(p), essential, work(p);
  for (Eigen::Index k = 0; k < steps; ++k) {
    for (Eigen::Index j = k; j < p; ++j) norms(j) = A.col(j).tail(m - k).norm();
    const double best = norms.tail(p - k).maxCoeff();
    Eigen::Index pick = -1;
    for (Eigen::Index j = k; j < p; ++j)
      if (norms(j) >= best * (1 - kTie) && (pick < 0 || perm[static_cast<std::size_t>(j)] < perm[static_cast<std::size_t>(pick)]))
        pick = j;
    A.col(k).swap(A.col(pick));
    std::swap(perm[static_cast<std::size_t>(k)], perm[static_cast<std::size_t>(pick)]);
    double tau = 0, beta = 0;
    essential.resize(m - k - 1);
    A.col(k).tail(m - k).makeHouseholder(essential, tau, beta);
    if (k + 1 < p) A.bottomRightCorner(m - k, p - k - 1).applyHouseholderOnTheLeft(essential, tau, work.data());
    A(k, k) = beta;
    A.col(k).tail(m - k - 1).setZero();
  }
  return A.topRows(steps).triangularView<Eigen::Upper>();
}

}  // namespace

ParamVec BaseParameters::map(const ParamVec& pi) const {
  ParamVec b(rank());
  for (int k = 0; k < rank(); ++k) {
    double s = pi(kept[static_cast<std::size_t>(k)]);
    for (std::size_t j = 0; j < regrouped.size(); ++j) s += beta(k, static_cast<Eigen::Index>(j)) * pi(regrouped[j]);
    b(k) = s;
  }
  return b;
}

BaseParameters find_base_parameters(const SerialArm& arm) {
  const int n = arm.dof(), p = arm.parameter_count();
  BaseParameters out;
  out.samples = samples_for(n, p);
  Eigen::MatrixXd W(out.samples * n, p);
  Uniform u(0x5EED0F6A5A17ULL);
  RegressorMat Y;
  for (int k = 0; k < out.samples; ++k) {
    const State4 s = random_state(u, n);
    arm.regressor(s.q, s.qd, s.v, s.a, s.v, Y);
    W.block(k * n, 0, n, p) = Y;
  }
  std::vector<int> perm;
  const Eigen::MatrixXd R = pivoted_qr(std::move(W), perm);
  const double r00 = std::abs(R(0, 0));
  int rank = 0;
  while (rank < R.rows() && std::abs(R(rank, rank)) > out.tolerance * r00) ++rank;
  for (int k = 0; k < p; ++k) (k < rank ? out.kept : out.regrouped).push_back(perm[static_cast<std::size_t>(k)]);
  // W P = Q [R11 R12]: the regrouped columns are W_kept R11⁻¹ R12.
  out.beta = R.topLeftCorner(rank, rank).triangularView<Eigen::Upper>().solve(R.block(0, rank, rank, p - rank));
  for (Eigen::Index i = 0; i < out.beta.size(); ++i)
    if (std::abs(out.beta.data()[i]) < 1e-10) out.beta.data()[i] = 0;  // round-off of an exact zero
  return out;
}

// ---- The family -------------------------------------------------------------------------

struct SerialRegressors::Shared {
  SerialArm arm;  // the kinematics (its parameters are not used)
  BaseParameters base;
  std::vector<std::vector<int>> joint_cols;  // per joint: the base columns acting on it
  Eigen::MatrixXd mean_diag;                 // n x p: mean over configurations of M_ii(q) as a row times π
  std::vector<std::string> names;            // of the standard parameters
  std::vector<std::string> base_names;
  std::vector<int> base_column;              // per standard column: its base column, or -1
  int viscous_col = -1, armature_col = -1;   // first column of each block in π, or -1
  ModelTerms compensate;                     // the parts of the dynamics evaluated

  Shared(std::shared_ptr<const SerialDescription> d, DriveTerms terms, ModelTerms c)
      : arm(std::move(d), {}, terms), compensate(c) {
    const int n = arm.dof(), p = arm.parameter_count();
    names = arm.parameter_names();
    base = find_base_parameters(arm);
    base_column.assign(static_cast<std::size_t>(p), -1);
    for (int k = 0; k < base.rank(); ++k) base_column[static_cast<std::size_t>(base.kept[static_cast<std::size_t>(k)])] = k;
    int col = 10 * n;
    if (terms.armature) armature_col = col, col += n;
    if (terms.viscous) viscous_col = col;
    // A readable name for each base parameter: the column kept, and what is regrouped into it.
    for (int k = 0; k < base.rank(); ++k) {
      std::string s = names[static_cast<std::size_t>(base.kept[static_cast<std::size_t>(k)])];
      int terms_added = 0;
      for (std::size_t j = 0; j < base.regrouped.size(); ++j)
        if (base.beta(k, static_cast<Eigen::Index>(j)) != 0) ++terms_added;
      if (terms_added) s += " (+ " + std::to_string(terms_added) + " regrouped)";
      base_names.push_back(s);
    }
    // The base columns that act on each joint, and the mean diagonal of M.
    joint_cols.assign(static_cast<std::size_t>(n), {});
    Eigen::MatrixXd nonzero = Eigen::MatrixXd::Zero(n, base.rank());
    mean_diag = Eigen::MatrixXd::Zero(n, p);
    Uniform u(0xD1A6ULL);
    RegressorMat Y, Y0;
    const int samples = 64;
    const JVec zero = JVec::Zero(n);
    for (int k = 0; k < samples; ++k) {
      const State4 s = random_state(u, n);
      arm.regressor(s.q, s.qd, s.v, s.a, s.qd, Y);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < base.rank(); ++c) nonzero(i, c) = std::max(nonzero(i, c), std::abs(Y(i, base.kept[static_cast<std::size_t>(c)])));
      arm.regressor(s.q, zero, zero, zero, zero, Y0);
      for (int i = 0; i < n; ++i) {
        JVec e = zero;
        e(i) = 1;
        arm.regressor(s.q, zero, zero, e, zero, Y);
        mean_diag.row(i) += (Y.row(i) - Y0.row(i)) / samples;
      }
    }
    const double scale = nonzero.maxCoeff();
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < base.rank(); ++c)
        if (nonzero(i, c) > 1e-12 * scale) joint_cols[static_cast<std::size_t>(i)].push_back(c);
  }

  // π with the reflected actuator terms of a flexible arm (6.3.5) added.
  ParamVec standard(const PlantParameters& pp) const {
    ParamVec pi = pp.link;
    if (pi.size() != arm.parameter_count())
      throw std::invalid_argument("serial regressor: the plant has " + std::to_string(pi.size()) +
                                  " standard parameters, the regressor " + std::to_string(arm.parameter_count()));
    const int n = arm.dof();
    if (pp.Je.size() == n && armature_col >= 0) pi.segment(armature_col, n) += pp.Je;
    if (pp.Be.size() == n && viscous_col >= 0) pi.segment(viscous_col, n) += pp.Be;
    return pi;
  }
};

namespace {

enum class Kind { standard, base, jointwise, decoupled };

class SerialRegressor final : public Regressor {
 public:
  SerialRegressor(std::shared_ptr<const SerialRegressors::Shared> s, Kind k) : s_(std::move(s)), kind_(k) {
    const int n = s_->arm.dof();
    switch (kind_) {
      case Kind::standard: m_ = s_->arm.parameter_count(); break;
      case Kind::base: m_ = s_->base.rank(); break;
      case Kind::jointwise:
        m_ = 0;
        for (const auto& c : s_->joint_cols) m_ += static_cast<int>(c.size());
        break;
      case Kind::decoupled: m_ = 2 * n; break;
    }
    if (m_ > kMaxParams)
      throw std::invalid_argument(std::string("regressor ") + name() + ": " + std::to_string(m_) +
                                  " parameters; racsim takes up to " + std::to_string(kMaxParams) + " (use base)");
  }
  const char* name() const override {
    switch (kind_) {
      case Kind::standard: return "standard";
      case Kind::base: return "base";
      case Kind::jointwise: return "jointwise";
      default: return "decoupled";
    }
  }
  int dof() const override { return s_->arm.dof(); }
  int size() const override { return m_; }

  void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const override {
    const int n = s_->arm.dof();
    const ModelTerms& t = s_->compensate;
    if (kind_ == Kind::standard) {
      s_->arm.regressor(q, qd, v, a, v, W, t);
      return;
    }
    if (kind_ == Kind::decoupled) {
      W.setZero(n, 2 * n);
      for (int i = 0; i < n; ++i) {
        W(i, i) = t.inertia ? a(i) : 0.0;
        W(i, n + i) = t.friction ? v(i) : 0.0;
      }
      return;
    }
    if (kind_ == Kind::base) {  // the kept columns written in place (no whole regressor gathered)
      s_->arm.regressor(q, qd, v, a, v, W, t, s_->base_column.data(), m_);
      return;
    }
    RegressorMat Y;
    s_->arm.regressor(q, qd, v, a, kind_ == Kind::jointwise ? qd : v, Y, t);
    const auto& kept = s_->base.kept;
    W.setZero(n, m_);
    int col = 0;
    for (int i = 0; i < n; ++i)
      for (int c : s_->joint_cols[static_cast<std::size_t>(i)]) W(i, col++) = Y(i, kept[static_cast<std::size_t>(c)]);
  }

  ParamVec true_parameters(const PlantParameters& pp) const override {
    const ParamVec pi = s_->standard(pp);
    if (kind_ == Kind::standard) return pi;
    const int n = s_->arm.dof();
    if (kind_ == Kind::decoupled) {
      ParamVec out(2 * n);
      for (int i = 0; i < n; ++i) {
        double md = 0;
        for (Eigen::Index c = 0; c < pi.size(); ++c) md += s_->mean_diag(i, c) * pi(c);
        out(i) = md;
        out(n + i) = s_->viscous_col >= 0 ? pi(s_->viscous_col + i) : 0.0;
      }
      return out;
    }
    const ParamVec b = s_->base.map(pi);
    if (kind_ == Kind::base) return b;
    ParamVec out(m_);
    int col = 0;
    for (int i = 0; i < n; ++i)
      for (int c : s_->joint_cols[static_cast<std::size_t>(i)]) out(col++) = b(c);
    return out;
  }

  std::vector<std::string> parameter_names() const override {
    const auto& arm = s_->arm;
    if (kind_ == Kind::standard) return s_->names;
    std::vector<std::string> out;
    if (kind_ == Kind::decoupled) {
      for (const auto& l : arm.description().links) out.push_back(l.joint + ".Md [" + std::string(l.prismatic ? "kg" : "kg*m^2") + "]");
      for (const auto& l : arm.description().links)
        out.push_back(l.joint + ".D [" + std::string(l.prismatic ? "N*s/m" : "N*m*s/rad") + "]");
      return out;
    }
    if (kind_ == Kind::base) return s_->base_names;
    for (int i = 0; i < arm.dof(); ++i)
      for (int c : s_->joint_cols[static_cast<std::size_t>(i)])
        out.push_back(s_->base_names[static_cast<std::size_t>(c)] + " (joint " + std::to_string(i + 1) + ")");
    return out;
  }

 private:
  std::shared_ptr<const SerialRegressors::Shared> s_;
  Kind kind_;
  int m_ = 0;
};

}  // namespace

namespace {
// The base set and the joint-wise split cost a few hundred regressor evaluations and a QR: a
// scenario's loading, checks and run share them (one arm description, the same options).
struct CacheKey {
  std::weak_ptr<const SerialDescription> d;
  const SerialDescription* raw;
  DriveTerms terms;
  ModelTerms compensate;
  bool same(const std::shared_ptr<const SerialDescription>& o, const DriveTerms& t, const ModelTerms& c) const {
    return raw == o.get() && !d.expired() && terms.armature == t.armature && terms.viscous == t.viscous &&
           terms.coulomb == t.coulomb && compensate.inertia == c.inertia && compensate.coriolis == c.coriolis &&
           compensate.gravity == c.gravity && compensate.friction == c.friction;
  }
};
}  // namespace

SerialRegressors::SerialRegressors(std::shared_ptr<const SerialDescription> d, DriveTerms terms, ModelTerms compensate) {
  static std::mutex mu;
  static std::vector<std::pair<CacheKey, std::weak_ptr<const Shared>>> cache;
  std::lock_guard<std::mutex> lock(mu);
  for (auto it = cache.begin(); it != cache.end();) {
    if (it->second.expired() || it->first.d.expired()) {
      it = cache.erase(it);
      continue;
    }
    if (it->first.same(d, terms, compensate)) {
      shared_ = it->second.lock();
      return;
    }
    ++it;
  }
  auto fresh = std::make_shared<const Shared>(d, terms, compensate);
  cache.push_back({CacheKey{d, d.get(), terms, compensate}, fresh});
  static std::shared_ptr<const Shared> last;  // the latest stays alive between a load's phases and its run
  last = fresh;
  shared_ = std::move(fresh);
}

std::unique_ptr<Regressor> SerialRegressors::make(const std::string& name) const {
  if (name == "standard") return std::make_unique<SerialRegressor>(shared_, Kind::standard);
  if (name == "base") return std::make_unique<SerialRegressor>(shared_, Kind::base);
  if (name == "jointwise") return std::make_unique<SerialRegressor>(shared_, Kind::jointwise);
  if (name == "decoupled") return std::make_unique<SerialRegressor>(shared_, Kind::decoupled);
  throw std::invalid_argument("unknown regressor of a serial arm: " + name);
}

std::string SerialRegressors::default_for(const std::string& scheme) const {
  if (scheme == "robust" || scheme == "flexible") return "jointwise";  // (4.6.5), (6.6.11) per joint
  if (scheme == "decentralized") return "decoupled";                 // (5.3.11)
  return "base";
}

}  // namespace racsim::model
