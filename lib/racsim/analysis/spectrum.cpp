#include "racsim/analysis/spectrum.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "racsim/control/balance.h"
#include "racsim/core/strings.h"
#include "racsim/sim/noise.h"

namespace racsim::analysis {

namespace {

Where where_of(const Eigen::VectorXd& w2, const std::vector<sim::StateEntry>& layout, int dof) {
  Where w;
  const double total = w2.sum();
  if (!(total > 0)) return w;
  w.joints.assign(static_cast<std::size_t>(dof), 0.0);
  double joint_total = 0;
  std::vector<std::pair<std::string, double>> states;
  for (const auto& e : layout) {
    double s = 0;
    for (int i = 0; i < e.size; ++i) {
      const double x = w2(e.offset + i) / total;
      s += x;
      if (e.kind == StateKind::joints && i < dof) {
        w.joints[static_cast<std::size_t>(i)] += x;
        joint_total += x;
      }
      states.emplace_back(e.label(i), x);
    }
    if (e.kind == StateKind::estimate) w.estimate += s;
    auto it = std::find_if(w.owners.begin(), w.owners.end(), [&](const auto& p) { return p.first == e.owner; });
    if (it == w.owners.end()) w.owners.emplace_back(e.owner, s);
    else it->second += s;
  }
  if (joint_total > 0)
    for (auto& j : w.joints) j /= joint_total;
  auto larger = [](const auto& a, const auto& b) { return a.second > b.second; };
  std::stable_sort(w.owners.begin(), w.owners.end(), larger);
  std::stable_sort(states.begin(), states.end(), larger);
  if (states.size() > 5) states.resize(5);
  w.states = std::move(states);
  return w;
}

}  // namespace

Where where(const Eigen::VectorXd& v, const std::vector<sim::StateEntry>& layout, int dof) {
  return where_of(v.cwiseAbs2(), layout, dof);
}
Where where(const Eigen::VectorXcd& v, const std::vector<sim::StateEntry>& layout, int dof) {
  return where_of(v.cwiseAbs2(), layout, dof);
}

std::string Where::summary() const {
  std::string out;
  for (std::size_t i = 0; i < owners.size() && i < 3; ++i) {
    if (owners[i].second < 0.05 && i > 0) break;
    out += (out.empty() ? "" : ", ") + owners[i].first + " " + format_short(100 * owners[i].second, 2) + " %";
  }
  if (!joints.empty()) {
    const auto j = std::max_element(joints.begin(), joints.end());
    if (joints.size() > 1 && *j > 0) out += " (joint " + std::to_string(j - joints.begin() + 1) + " " +
                                            format_short(100 * *j, 2) + " %)";
  }
  return out;
}

Benettin::Benettin(int n, int k) {
  if (k < 0) k = n;
  // A fixed pseudo-random start (splitmix64 of the index: the same bits with any compiler).
  Eigen::MatrixXd G(n, k);
  std::uint64_t z = 0x9e3779b97f4a7c15ULL;
  for (Eigen::Index j = 0; j < G.cols(); ++j)
    for (Eigen::Index i = 0; i < G.rows(); ++i)
      G(i, j) = static_cast<double>(sim::NoiseStream::splitmix64(z) >> 11) * 0x1.0p-53 - 0.5;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  Q_ = Eigen::MatrixXd::Identity(n, k);
  qr.householderQ().applyThisOnTheLeft(Q_);
  work_.resize(n, k);
  sums_ = mark_sums_ = Eigen::VectorXd::Zero(k);
  qr_ = Eigen::HouseholderQR<Eigen::MatrixXd>(n, k);
}

Eigen::VectorXd Benettin::second_half() const {
  if (!(T_ > mark_T_)) return Eigen::VectorXd::Constant(sums_.size(), std::numeric_limits<double>::quiet_NaN());
  return (sums_ - mark_sums_) / (T_ - mark_T_);
}

void Benettin::push(const Eigen::MatrixXd& Phi, double seconds) {
  work_.noalias() = Phi * Q_;
  push_product(work_, seconds);
}

void Benettin::push_product(const Eigen::MatrixXd& PhiQ, double seconds) {
  qr_.compute(PhiQ);
  const Eigen::MatrixXd& R = qr_.matrixQR();  // R on and above the diagonal
  Q_.setIdentity();  // the thin Q: the first k columns of the Householder product
  qr_.householderQ().applyThisOnTheLeft(Q_);
  // Signs: make R's diagonal positive, so that Q's columns follow the directions continuously.
  for (Eigen::Index j = 0; j < Q_.cols(); ++j) {
    const double r = R(j, j);
    if (r < 0) Q_.col(j) = -Q_.col(j);
    sums_(j) += std::log(std::abs(r));  // −inf for an annihilated direction
  }
  T_ += seconds;
}

Eigen::VectorXd Benettin::exponents() const {
  if (!(T_ > 0)) return Eigen::VectorXd::Constant(sums_.size(), std::numeric_limits<double>::quiet_NaN());
  return sums_ / T_;
}

EigenSystem eigen_sorted(const Eigen::MatrixXd& A0) {
  Eigen::MatrixXd A = A0;
  const Eigen::VectorXd d = control::balance(A);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  EigenSystem out;
  const Eigen::Index n = A.rows();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  const Eigen::VectorXcd ev = es.eigenvalues();
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return std::abs(ev(a)) > std::abs(ev(b)); });
  out.values.resize(n);
  out.vectors.resize(n, n);
  const Eigen::MatrixXcd V = es.eigenvectors();
  for (Eigen::Index k = 0; k < n; ++k) {
    out.values(k) = ev(order[static_cast<std::size_t>(k)]);
    Eigen::VectorXcd v = d.cast<std::complex<double>>().cwiseProduct(V.col(order[static_cast<std::size_t>(k)]));  // A0 = D A D^-1
    const double nv = v.norm();
    out.vectors.col(k) = nv > 0 ? Eigen::VectorXcd(v / nv) : v;
  }
  return out;
}

}  // namespace racsim::analysis
