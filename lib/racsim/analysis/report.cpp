#include "racsim/analysis/report.h"

#include <cmath>

#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/hdf5_util.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"

namespace racsim::analysis {

namespace {

std::string num(double x) {
  if (std::isinf(x)) return x > 0 ? "+inf" : "-inf";
  return format_short(x, 5);
}
}  // namespace

std::vector<std::string> report_lines(const Analysis& a) {
  std::vector<std::string> L;
  L.push_back("verdict      " + a.verdict());
  if (a.noise_removed)
    L.push_back("note         analysed along the noise-free run: the scenario's sensor noise and quantization are left out");
  L.push_back("loop         " + std::to_string(a.states) + " states (" + (a.forward ? "forward" : "central") +
              " differences); base period " + num(a.base) + " s, hyperperiod " +
              num(a.hyperperiod) + " s, window [" + num(a.from) + ", " + num(a.to) + "] s");
  L.push_back("lyapunov     lambda* = " + num(a.largest_non_neutral) + " 1/s (largest non-neutral), largest " + num(a.largest) +
              " 1/s; " + std::to_string(a.neutral) + " neutral direction" + (a.neutral == 1 ? "" : "s") +
              " (estimates); outside the estimates " + num(a.largest_loop) + " 1/s; resolution " + num(a.resolution) +
              " 1/s");
  int shown = 0;
  for (const auto& e : a.exponents) {
    if (shown == 6) break;
    if (!std::isfinite(e.value)) continue;
    L.push_back("  " + std::string(e.neutral ? "neutral " : "        ") + num(e.value) + " 1/s  " + e.where.summary());
    ++shown;
  }
  if (!a.frozen.empty()) {
    L.push_back("frozen time  rho max " + num(a.rho_max) + " at t = " + num(a.rho_max_t) + " s (rate " +
                num(std::log(a.rho_max) / a.hyperperiod) + " 1/s): " + a.rho_max_mode.where.summary());
    if (a.rho_first_unstable) L.push_back("             rho >= 1 first at t = " + num(*a.rho_first_unstable) + " s");
    else L.push_back("             rho < 1 over the whole window");
  }
  if (!a.floquet.empty()) {
    std::string m;
    int k = 0;
    for (const auto& f : a.floquet) {
      if (f.neutral) continue;
      if (k++ == 4) break;
      m += (m.empty() ? "" : ", ") + num(std::abs(f.value));
    }
    L.push_back("floquet      period " + num(a.floquet_period) + " s: largest non-neutral |multipliers| " + m);
  }
  if (a.kinked_maps > 0)
    L.push_back("jumps        " + std::to_string(a.kinked_maps) + " of " + std::to_string(a.maps) +
                " maps jump across some column's +-step (a Coulomb friction reversal inside an integrator step): "
                "the smooth side's derivative was taken (" + std::to_string(a.kinks) + " columns" +
                (a.unresolved_maps > 0 ? "; " + std::to_string(a.unresolved_maps) +
                                             " maps with a jump on both sides of a column: no frozen point from them"
                                       : std::string()) + ")");
  L.push_back("cost         " + std::to_string(a.plant_steps) + " plant steps, " + num(a.seconds) + " s CPU");
  return L;
}

void write_analysis_h5(const std::string& path, const Analysis& a, const AnalysisSource& src) {
  using namespace io;
  h5_init();
  AtomicFile out(path);
  const hid_t f = h5_create_private(out.temp_path());
  h5_attr(f, "kind", std::string("racsim analyze"));
  h5_attr(f, "Conventions", std::string(kCfConventions));
  h5_attr(f, "racsim_version", std::string(version()));
  h5_attr(f, "scenario", to_yaml(a.scenario));
  h5_attr(f, "scenario_source", src.source);
  h5_attr(f, "overrides", join(src.overrides, "\n"));
  h5_attr(f, "seed", a.scenario.noise.seed);
  h5_attr(f, "noise_removed", std::string(a.noise_removed ? "yes: analysed along the noise-free run" : "no"));
  h5_attr(f, "verdict", a.verdict());
  h5_attr(f, "stable", static_cast<std::uint64_t>(a.stable() ? 1 : 0));
  h5_attr(f, "diverged", static_cast<std::uint64_t>(a.diverged ? 1 : 0));
  const double win[2] = {a.from, a.to};
  h5_attr(f, "window", win, 2);
  h5_attr(f, "hyperperiod", &a.hyperperiod, 1);
  h5_attr(f, "base_period", &a.base, 1);
  h5_attr(f, "lambda_star", &a.largest_non_neutral, 1);
  h5_attr(f, "lambda_max", &a.largest, 1);
  h5_attr(f, "lambda_loop", &a.largest_loop, 1);
  h5_attr(f, "resolution", &a.resolution, 1);
  h5_attr(f, "convergence", &a.convergence, 1);
  h5_attr(f, "lambda_neutral", &a.largest_neutral, 1);
  h5_attr(f, "rho_max", &a.rho_max, 1);
  h5_attr(f, "rho_max_t", &a.rho_max_t, 1);
  h5_attr(f, "neutral", static_cast<std::uint64_t>(a.neutral));
  h5_attr(f, "plant_steps", static_cast<std::uint64_t>(a.plant_steps));
  h5_attr(f, "maps", static_cast<std::uint64_t>(a.maps));
  h5_attr(f, "kinked_maps", static_cast<std::uint64_t>(a.kinked_maps));
  h5_attr(f, "unresolved_maps", static_cast<std::uint64_t>(a.unresolved_maps));
  h5_attr(f, "method", std::string(a.forward ? "forward" : "central") +
                           " differences of the loop's base-period map (docs/analysis.md)");

  // The state vector's labels: the dimension of the exponents' directions.
  std::vector<std::string> labels;
  for (const auto& e : a.layout)
    for (int i = 0; i < e.size; ++i) labels.push_back(e.label(i));
  const hid_t st = h5_string_dimension(f, "state", labels, "entry of the loop's state vector");
  const hid_t ex = h5_number_dimension(f, "exponent", a.exponents.size(), "Lyapunov exponent index, largest first");
  const hid_t g = h5_check(H5Gcreate2(f, "lyapunov", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /lyapunov");
  std::vector<double> v, neutral, est;
  for (const auto& e : a.exponents) {
    v.push_back(e.value);
    neutral.push_back(e.neutral ? 1 : 0);
    est.push_back(e.where.estimate);
  }
  auto put = [&](hid_t loc, const char* name, const std::vector<double>& d, const char* units, const std::string& what,
                 hid_t dim) {
    h5_put(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d.data(), d.size(), 0, H5Meta{units, what, false},
           H5Dims{dim, -1});
  };
  put(g, "exponents", v, "1/s", "Lyapunov exponents of the loop along the window (Benettin QR), largest first", ex);
  put(g, "neutral", neutral, "1", "1 for a neutral direction (|lambda| <= tol, mostly in the estimates)", ex);
  put(g, "estimate_share", est, "1", "share of the direction's |v|^2 in the parameter estimates", ex);
  H5Gclose(g);

  if (!a.frozen.empty()) {
    const hid_t fg = h5_check(H5Gcreate2(f, "frozen", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /frozen");
    std::vector<double> t, rho, rate, nn, joint;
    std::vector<std::string> owner;
    for (const auto& p : a.frozen) {
      t.push_back(p.t);
      rho.push_back(p.rho);
      rate.push_back(p.rate);
      nn.push_back(p.neutral);
      joint.push_back(p.joint);
      owner.push_back(p.owner);
    }
    const hid_t td = h5_put_open(fg, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, t.data(), t.size(), 0,
                                 H5Meta{"s", "start of the hyperperiod whose map is analysed", false});
    h5_make_dimension(td, "time");
    put(fg, "rho", rho, "1", "frozen-time spectral radius: largest non-neutral |eigenvalue| of the hyperperiod map", td);
    put(fg, "rate", rate, "1/s", "ln(rho) / hyperperiod", td);
    put(fg, "neutral", nn, "1", "neutral eigenvalues left out", td);
    put(fg, "joint", joint, "1", "joint the dominant mode lives in most (0: none)", td);
    h5_put_strings(fg, "owner", owner, H5Meta{nullptr, "block the dominant mode lives in most", false}, H5Dims{td, -1});
    H5Dclose(td);
    H5Gclose(fg);
  }
  if (!a.floquet.empty()) {
    const hid_t fq = h5_check(H5Gcreate2(f, "floquet", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /floquet");
    h5_attr(fq, "period", &a.floquet_period, 1);
    const hid_t md = h5_number_dimension(fq, "multiplier", a.floquet.size(), "Floquet multiplier index, largest first");
    std::vector<double> re, im, nn;
    for (const auto& m : a.floquet) {
      re.push_back(m.value.real());
      im.push_back(m.value.imag());
      nn.push_back(m.neutral ? 1 : 0);
    }
    put(fq, "real", re, "1", "real part of the multiplier", md);
    put(fq, "imag", im, "1", "imaginary part of the multiplier", md);
    put(fq, "neutral", nn, "1", "1 for a neutral multiplier", md);
    H5Dclose(md);
    H5Gclose(fq);
  }
  H5Dclose(st);
  H5Dclose(ex);
  if (H5Fclose(f) < 0) h5_fail("close " + path);
  out.commit();
}

}  // namespace racsim::analysis
