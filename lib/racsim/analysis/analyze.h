#pragma once
// racsim analyze: the stability of the sampled-data loop along its nominal run
// (docs/analysis.md). From the Jacobians J_k of linearize.h:
//
// - frozen time: the eigenvalues of the hyperperiod map Φ(t) = J_{k+H−1} ⋯ J_k (H base
//   periods: every task runs in it) at every hyperperiod of the window; ρ(t) is the
//   largest non-neutral |μ|, and its mode says which block and joint set it. Where
//   the reference moves little in a hyperperiod this is the loop frozen at t (the
//   plant linearized there, W frozen); ρ(t) ≥ 1 is a local loss of stability, where
//   bursts start.
// - the Lyapunov spectrum of the product over the window (spectrum.h): its largest
//   non-neutral exponent λ* decides the loop's stability along the run (λ* < 0:
//   stable with margin −λ* 1/s).
// - neutral directions (spectrum.h), reported apart.
// - Floquet multipliers, given a period of the reference over an event-free window:
//   the eigenvalues of the period's map.
//
// Every map is taken in coordinates scaled by each state's RMS over the window
// (Where shares are of the scaled state). The analysis runs the scenario without its sensor noise and quantization (the
// nominal run), and says so.

#include <cmath>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "racsim/analysis/spectrum.h"
#include "racsim/sim/scenario.h"
#include "racsim/sim/simulation.h"

namespace racsim::analysis {

struct AnalyzeOptions {
  std::optional<double> from, to;  ///< the window, s (default: the whole run)
  std::optional<double> period;    ///< the reference's period, s, for Floquet multipliers
  double neutral_tol = 0.2;        ///< 1/s: |λ| below it, in the estimates, is neutral (docs/analysis.md)
  double neutral_share = 0.5;      ///< the estimates' least share of a neutral direction
  bool frozen = true;              ///< the frozen-time analysis (an eigenproblem per hyperperiod)
  double relative_step = 1e-4;     ///< the central differences' δ
  /// Differences: central (2 n_x + 1 base periods per base period, with the one-sided quotients
  /// compared: a jump of the map is found and stepped around, linearize.h) or forward (n_x + 1,
  /// no check); central by default.
  enum class Differences { automatic, central, forward } differences = Differences::automatic;
  /// Frozen-time points: every hyperperiod up to this many in the window, else evenly spaced
  /// hyperperiods (an eigenproblem each); 0: 2500 up to 64 states, 200 above.
  int frozen_points = 0;
  /// The largest exponents computed (Benettin's Q is n_x x k); 0: all up to 64 states, else 32.
  int exponents = 0;
  /// With k < n_x exponents: where no frozen point or Floquet map needs the whole hyperperiod's map,
  /// Φ Q is taken by differences along Q's k columns over the hyperperiod (2 k runs of it, against
  /// 2 n_x base periods per base period): the same exponents to the differences' accuracy. False:
  /// the whole Φ every hyperperiod (the tests compare the two).
  bool directional = true;
};

/// One eigenvalue of a map, with where its mode lives.
struct Mode {
  std::complex<double> value;
  double rate = 0;  ///< ln|μ| / (the map's span), 1/s
  bool neutral = false;
  Where where;
};

struct FrozenPoint {
  double t = 0;       ///< s, the start of the hyperperiod
  double rho = 0;     ///< the largest non-neutral |μ|
  double rate = 0;    ///< ln ρ / T_H, 1/s
  int neutral = 0;    ///< neutral eigenvalues left out
  std::string owner;  ///< the block the dominant mode lives in most
  int joint = 0;      ///< its joint (1-based; 0 when none)
};

struct Exponent {
  double value = 0;  ///< 1/s (−inf: annihilated, e.g. a delay slot overwritten every sample)
  bool neutral = false;
  Where where;       ///< of its Gram–Schmidt direction at the window's end
};

struct Analysis {
  sim::Scenario scenario;  ///< as analysed (resolved, without noise)
  bool noise_removed = false;
  bool forward = false;  ///< forward differences (else central)
  double tick = 0, base = 0, hyperperiod = 0;  ///< s
  double from = 0, to = 0;                     ///< the window actually analysed, s
  int states = 0;
  std::vector<sim::StateEntry> layout;
  Eigen::VectorXd scales;  ///< each state's RMS over the window: the coordinates' units
  sim::RunResult nominal;  ///< the nominal run up to the window's end (or its divergence)
  bool diverged = false;

  std::vector<Exponent> exponents;  ///< largest first
  double largest = 0;               ///< of all exponents
  double largest_non_neutral = 0;   ///< λ*, 1/s (−inf when every direction is neutral or annihilated)
  double largest_loop = 0;          ///< the largest exponent whose direction lies mostly outside the estimates
  /// 1/s: ln(largest scale / smallest) / window, the most a finite window's exponent can move under a
  /// change of the states' units (the scaling's); an |exponent| below it is not resolved
  double resolution = 0;
  double convergence = 0;       ///< |λ* over the window − λ* over its second half|, 1/s (in the resolution)
  double largest_neutral = 0;   ///< the largest neutral exponent (−inf: none), reported apart
  bool all_neutral_of_k = false;  ///< every computed exponent neutral, more not computed
  int neutral = 0;

  std::vector<FrozenPoint> frozen;
  double rho_max = 0, rho_max_t = 0;  ///< the largest frozen ρ and when
  Mode rho_max_mode;
  std::optional<double> rho_first_unstable;  ///< the first t with ρ ≥ 1

  std::vector<Mode> floquet;  ///< with a period: the multipliers, largest first
  double floquet_period = 0;

  long maps = 0;         ///< hyperperiod maps taken along the window
  /// Of them, those with a column (or direction) across which the simulated map jumps (a Coulomb
  /// friction reversal inside an integrator step): taken by the one-sided quotient (linearize.h).
  long kinked_maps = 0;
  long kinks = 0;        ///< such columns in all
  /// Maps (columns) with a jump on both sides of some column within its step: no smooth side to
  /// take. Such maps give no frozen point.
  long unresolved_maps = 0, unresolved = 0;
  long plant_steps = 0;  ///< integrator steps the analysis took (nominal and perturbed)
  double seconds = 0;    ///< its CPU time

  /// The verdict is "stable": λ* < 0 beyond the resolution (an undecided loop is not stable).
  bool stable() const { return !diverged && !undecided() && largest_non_neutral < 0; }
  /// λ* is within the window's resolution (and the nominal did not diverge): undecided.
  bool undecided() const {
    return !diverged && (all_neutral_of_k || !(std::abs(largest_non_neutral) >= resolution));
  }
  std::string verdict() const;  ///< one line: stable or not, the margin, what sets it
};

/// The analysis of a resolved scenario. Throws InputError for a window outside the run, an
/// empty window (less than one hyperperiod) or a Floquet period that does not fit.
Analysis analyze(const sim::Scenario& resolved, const AnalyzeOptions& opt);

/// The scenario without sensor noise and quantization; `removed` says whether it had some.
sim::Scenario without_noise(const sim::Scenario& s, bool* removed);

}  // namespace racsim::analysis
