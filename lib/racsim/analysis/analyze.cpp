#include "racsim/analysis/analyze.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "racsim/analysis/linearize.h"
#include "racsim/core/cpu_time.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"

namespace racsim::analysis {

namespace {

bool any_nonzero(const Diag& d) {
  return std::any_of(d.values.begin(), d.values.end(), [](double v) { return v != 0; });
}

// 1 where the state vector holds a parameter estimate.
Eigen::VectorXd estimate_mask(const std::vector<sim::StateEntry>& layout, int n) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n);
  for (const auto& e : layout)
    if (e.kind == StateKind::estimate) m.segment(e.offset, e.size).setOnes();
  return m;
}

// The modes of a map spanning `seconds`, neutral ones marked; where() for the first
// `detailed` non-neutral ones (largest first), the estimates' share for every one.
std::vector<Mode> modes_of(const Eigen::MatrixXd& Phi, double seconds, const Linearization& lin,
                           const AnalyzeOptions& opt, const Eigen::VectorXd& mask, int detailed) {
  const EigenSystem es = eigen_sorted(Phi);
  std::vector<Mode> out;
  for (Eigen::Index k = 0; k < es.values.size(); ++k) {
    Mode m;
    m.value = es.values(k);
    m.rate = std::log(std::abs(m.value)) / seconds;
    const Eigen::VectorXd v2 = es.vectors.col(k).cwiseAbs2();
    m.where.estimate = v2.dot(mask) / v2.sum();
    m.neutral = std::abs(m.rate) <= opt.neutral_tol && m.where.estimate >= opt.neutral_share;
    if (!m.neutral && detailed > 0) {
      m.where = where(Eigen::VectorXcd(es.vectors.col(k)), lin.layout(), lin.dof());
      --detailed;
    }
    out.push_back(std::move(m));
  }
  return out;
}

int main_joint(const Where& w) {
  if (w.joints.empty()) return 0;
  const auto j = std::max_element(w.joints.begin(), w.joints.end());
  return *j > 0 ? static_cast<int>(j - w.joints.begin()) + 1 : 0;
}

}  // namespace

sim::Scenario without_noise(const sim::Scenario& s, bool* removed) {
  sim::Scenario out = s;
  const auto& n = s.noise;
  *removed = any_nonzero(n.q) || any_nonzero(n.qd) || any_nonzero(n.quantization.q) || any_nonzero(n.quantization.qd);
  if (s.ft_sensor) {  // the F/T sensor's noise too (its filter and delay stay: they are the loop's)
    *removed = *removed || s.ft_sensor->noise.force > 0 || s.ft_sensor->noise.torque > 0;
    out.ft_sensor->noise.force = out.ft_sensor->noise.torque = 0;
  }
  out.noise.q = Diag(0.0);
  out.noise.qd = Diag(0.0);
  out.noise.quantization.q = Diag(0.0);
  out.noise.quantization.qd = Diag(0.0);
  return out;
}

Analysis analyze(const sim::Scenario& resolved, const AnalyzeOptions& opt) {
  const double cpu0 = thread_cpu_seconds();
  Analysis a;
  a.scenario = without_noise(resolved, &a.noise_removed);
  Linearization lin(a.scenario);
  lin.relative_step = opt.relative_step;
  lin.forward = opt.differences == AnalyzeOptions::Differences::forward;
  a.forward = lin.forward;
  const double h = lin.tick();
  a.tick = h;
  a.base = static_cast<double>(lin.base()) * h;
  a.hyperperiod = static_cast<double>(lin.hyper()) * h;
  a.states = lin.size();
  a.layout = lin.layout();

  // The window, on the hyperperiod grid: from rounded up, to rounded down.
  const double dur = resolved.duration;
  const double from = opt.from.value_or(0.0), to = opt.to.value_or(dur);
  if (!(from >= 0 && from <= dur)) throw InputError("--from " + format_number(from) + ": outside the run [0, " + format_number(dur) + "] s");
  if (!(to >= 0 && to <= dur)) throw InputError("--to " + format_number(to) + ": outside the run [0, " + format_number(dur) + "] s");
  const long H = lin.hyper();
  // Not before the loop is closed (startup): there some held outputs are still their initial 0,
  // and an arm that starts at rest has q' = 0 exactly, where its Coulomb friction is not
  // differentiable (a difference quotient across sign(q') is the friction level over the step).
  const long n_from = ((std::max({sim::ticks(from, h), lin.startup(), 1L}) + H - 1) / H) * H;
  const long n_to = n_from + ((sim::ticks(to, h) - n_from) / H) * H;
  if (!(to > from) || n_to <= n_from)
    throw InputError("--from " + format_number(from) + " --to " + format_number(to) +
                     ": an empty window (it must hold at least one hyperperiod, " + format_number(a.hyperperiod) + " s)");
  a.from = static_cast<double>(n_from) * h;
  a.to = static_cast<double>(n_to) * h;
  long n_period = 0;
  if (opt.period) {
    const double P = *opt.period;
    n_period = sim::ticks(P, h);
    if (!(P > 0) || n_period % H != 0 || std::abs(static_cast<double>(n_period) * h - P) > 1e-9 * P)
      throw InputError("--period " + format_number(P) + ": expected a multiple of the hyperperiod " +
                       format_number(a.hyperperiod) + " s");
    if (n_from + n_period > n_to)
      throw InputError("--period " + format_number(P) + ": longer than the window [" + format_number(a.from) + ", " +
                       format_number(a.to) + "] s");
    for (const auto& e : resolved.events) {
      const long ne = sim::ticks(e.t, h);
      if (ne >= n_from && ne < n_from + n_period)
        throw InputError("--period " + format_number(P) + ": the event at t = " + format_number(e.t) + " s (" + e.param +
                         ") falls in the period from " + format_number(a.from) +
                         " s: Floquet multipliers need an event-free window (move --from)");
    }
    a.floquet_period = static_cast<double>(n_period) * h;
  }

  // The exponents are taken in coordinates scaled by each state's RMS over the window: in the
  // raw ones (rad beside 600 N*m) a finite window's exponents carry a bias up to
  // ln(max scale / min scale) / window (docs/analysis.md).
  const Eigen::VectorXd D = lin.rms_scales(n_from, n_to);
  const Eigen::VectorXd Dinv = D.cwiseInverse();
  a.scales = D;
  bool alive = lin.skip(n_from);
  const int n = lin.size();
  const long periods = (n_to - n_from) / H;
  const long frozen_points = opt.frozen_points > 0 ? opt.frozen_points : (n <= 64 ? 2500 : 200);
  const long frozen_stride = std::max(1L, (periods + frozen_points - 1) / frozen_points);
  long period_index = 0;
  const int k_exp = opt.exponents > 0 ? std::min(opt.exponents, n) : (n <= 64 ? n : 32);
  Benettin ben(n, k_exp);
  const Eigen::VectorXd mask = estimate_mask(lin.layout(), n);
  Eigen::MatrixXd J(n, n), Phi(n, n), Mono = Eigen::MatrixXd::Identity(n, n);
  a.rho_max = 0;
  Eigen::MatrixXd tmp(n, n), V(n, k_exp), PhiQ(n, k_exp);
  const long n_mid = n_from + ((n_to - n_from) / H / 2) * H;
  bool marked = false;
  long pushed_to = n_from;
  while (alive && lin.now() < n_to) {
    const double t0 = static_cast<double>(lin.now()) * h;
    if (!marked && lin.now() >= n_mid) {
      ben.mark();
      marked = true;
    }
    // Frozen time, once the loop is closed (before, some held outputs are still the initial 0).
    const bool frozen_here = period_index++ % frozen_stride == 0 && opt.frozen && lin.now() >= lin.startup();
    const bool in_period = n_period > 0 && lin.now() - n_from < n_period;
    const long kinks_before = lin.kinks(), unresolved_before = lin.unresolved();
    ++a.maps;
    auto count_jumps = [&] {  // this map's jumps; true when one had no smooth side
      a.kinked_maps += lin.kinks() > kinks_before;
      const bool unresolved = lin.unresolved() > unresolved_before;
      a.unresolved_maps += unresolved;
      return unresolved;
    };
    if (opt.directional && k_exp < n && !frozen_here && !in_period) {
      // Only the spectrum's k directions: Φ Q by differences along them, not the whole Φ.
      V.noalias() = D.asDiagonal() * ben.directions();  // scaled coordinates -> raw
      lin.directional(V, H, PhiQ);
      alive = lin.skip(H);
      PhiQ.array().colwise() *= Dinv.array();
      if (alive) ben.push_product(PhiQ, static_cast<double>(H) * h), pushed_to = lin.now();
      count_jumps();
      continue;
    }
    long done = 0;
    for (; done < H && alive; done += lin.base()) {
      alive = lin.step(J);
      if (done == 0) Phi = J;
      else {
        tmp.noalias() = J * Phi;
        Phi.swap(tmp);
      }
    }
    const double span = static_cast<double>(done) * h;
    const bool unresolved = count_jumps();
    // The map in scaled coordinates, D^-1 Phi D.
    Phi.array().colwise() *= Dinv.array();
    Phi.array().rowwise() *= D.transpose().array();
    ben.push(Phi, span);
    pushed_to = static_cast<long>(std::lround(t0 / h)) + done;
    if (n_period > 0 && lin.now() - n_from <= n_period) {
      tmp.noalias() = Phi * Mono;
      Mono.swap(tmp);
      if (lin.now() - n_from == n_period) a.floquet = modes_of(Mono, a.floquet_period, lin, opt, mask, n);
    }
    // A map with a column that jumps on both sides is no derivative: no frozen point from it.
    if (frozen_here && done == H && !unresolved) {
      const auto modes = modes_of(Phi, span, lin, opt, mask, 1);
      FrozenPoint fp;
      fp.t = t0;
      bool found = false;
      for (const auto& m : modes) {  // largest first: the first non-neutral one sets rho
        if (m.neutral) {
          ++fp.neutral;
          continue;
        }
        if (found) continue;
        found = true;
        fp.rho = std::abs(m.value);
        fp.owner = m.where.owners.empty() ? "" : m.where.owners.front().first;
        fp.joint = main_joint(m.where);
      }
      fp.rate = std::log(fp.rho) / span;
      if (fp.rho >= 1 && !a.rho_first_unstable) a.rho_first_unstable = t0;
      if (fp.rho > a.rho_max || a.frozen.empty()) {
        a.rho_max = fp.rho;
        a.rho_max_t = t0;
        for (const auto& m : modes)
          if (!m.neutral) {
            a.rho_max_mode = m;
            break;
          }
      }
      a.frozen.push_back(std::move(fp));
    }
  }
  a.diverged = !alive;
  a.nominal = lin.result();
  // The window the exponents span: up to the last map pushed (a divergence inside a hyperperiod
  // ends it there, or at that hyperperiod's start on the directional path).
  a.to = std::min(a.to, static_cast<double>(pushed_to) * h);

  const Eigen::VectorXd ex = ben.exponents(), ex2 = ben.second_half();
  a.largest = -std::numeric_limits<double>::infinity();
  a.largest_non_neutral = -std::numeric_limits<double>::infinity();
  a.largest_loop = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < k_exp; ++j) {
    Exponent e;
    e.value = ex(j);
    e.where = where(Eigen::VectorXd(ben.directions().col(j)), lin.layout(), lin.dof());  // once per exponent
    e.neutral = std::abs(e.value) <= opt.neutral_tol && e.where.estimate >= opt.neutral_share;
    if (e.neutral) ++a.neutral;
    else a.largest_non_neutral = std::max(a.largest_non_neutral, e.value);
    a.largest = std::max(a.largest, e.value);
    if (e.where.estimate < opt.neutral_share) a.largest_loop = std::max(a.largest_loop, e.value);
    a.exponents.push_back(std::move(e));
  }
  std::stable_sort(a.exponents.begin(), a.exponents.end(),
                   [](const Exponent& x, const Exponent& y) { return x.value > y.value; });
  // The resolution: what a change of the states' units can move a finite window's exponent,
  // and how far λ* still moves between the whole window and its second half.
  const double window = a.to - a.from;
  a.resolution = window > 0 ? std::log(D.maxCoeff() / D.minCoeff()) / window : HUGE_VAL;
  a.largest_neutral = -std::numeric_limits<double>::infinity();
  for (const auto& e : a.exponents)
    if (e.neutral) a.largest_neutral = std::max(a.largest_neutral, e.value);
  if (std::isfinite(a.largest_non_neutral))
    for (int j = 0; j < k_exp; ++j)
      if (ex(j) == a.largest_non_neutral && std::isfinite(ex2(j))) {
        a.convergence = std::abs(ex(j) - ex2(j));
        a.resolution = std::max(a.resolution, a.convergence);
      }
  // Every computed exponent neutral, with more not computed: λ* is not known.
  a.all_neutral_of_k = k_exp < n && a.neutral == k_exp;
  a.plant_steps = lin.plant_steps();
  a.kinks = lin.kinks();
  a.unresolved = lin.unresolved();
  a.seconds = thread_cpu_seconds() - cpu0;
  return a;
}

std::string Analysis::verdict() const {
  const Exponent* top = nullptr;
  for (const auto& e : exponents)
    if (!e.neutral) {
      top = &e;
      break;
    }
  std::string where_s = top ? " (" + top->where.summary() + ")" : "";
  std::string v;
  if (!diverged && all_neutral_of_k)
    v = "undecided: the " + std::to_string(exponents.size()) +
        " exponents computed are all neutral (--exponents more)";
  else if (diverged)
    v = "unstable: the nominal run diverged at t = " + format_short(nominal.diverged_time, 4) + " s (" + nominal.reason +
        "); lambda* = " + format_short(largest_non_neutral, 4) + " 1/s before it" + where_s;
  else if (undecided())
    v = "undecided: lambda* = " + format_short(largest_non_neutral, 4) + " 1/s" + where_s +
        " is within the window's resolution +-" + format_short(resolution, 3) +
        " 1/s (a longer window resolves it); outside the estimates " + format_short(largest_loop, 4) + " 1/s";
  else if (largest_non_neutral >= 0)
    v = "unstable: lambda* = +" + format_short(largest_non_neutral, 4) + " 1/s" + where_s;
  else
    v = "stable: margin " + format_short(-largest_non_neutral, 4) + " 1/s (lambda* = " + format_short(largest_non_neutral, 4) +
        " 1/s" + where_s + ")";
  if (neutral > 0 && largest_neutral > 0)
    v += "; neutral estimate directions up to +" + format_short(largest_neutral, 3) + " 1/s";
  if (!frozen.empty()) {
    v += "; frozen-time rho max " + format_short(rho_max, 5) + " at t = " + format_short(rho_max_t, 4) + " s";
    if (rho_first_unstable) v += ", rho >= 1 first at t = " + format_short(*rho_first_unstable, 4) + " s";
  }
  return v;
}

}  // namespace racsim::analysis
