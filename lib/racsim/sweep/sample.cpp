#include "racsim/sweep/sample.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/sim/noise.h"

namespace racsim::sweep {

namespace {

const std::vector<std::string> kMethods{"lhs", "sobol", "random"};

// A uniform double in [0, 1) from 53 bits of splitmix64.
double uniform(std::uint64_t& z) { return static_cast<double>(sim::NoiseStream::splitmix64(z) >> 11) * 0x1.0p-53; }

// An index in [0, n) (n < 2^32: the product's high half is unbiased to 2^-32, and the same bits
// everywhere).
std::size_t below(std::uint64_t& z, std::size_t n) {
  return static_cast<std::size_t>(((sim::NoiseStream::splitmix64(z) >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

// Joe & Kuo (2008), new-joe-kuo-6.21201: dimensions 2 to 12 (dimension 1 is van der Corput's):
// the degree s of the primitive polynomial, its coefficients a, the initial m_1..m_s.
struct SobolDim {
  int s;
  unsigned a;
  std::array<unsigned, 5> m;
};
constexpr SobolDim kSobol[kSobolMaxKeys - 1] = {
    {1, 0, {1}},          {2, 1, {1, 3}},          {3, 1, {1, 3, 1}},        {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}}, {4, 4, {1, 3, 5, 13}},   {5, 2, {1, 1, 5, 5, 17}}, {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}}, {5, 11, {1, 1, 5, 1, 1}}, {5, 13, {1, 1, 1, 3, 11}},
};

// The 32 direction numbers of dimension j (0: van der Corput), scaled by 2^32.
std::array<std::uint32_t, 32> directions(std::size_t j) {
  std::array<std::uint32_t, 32> v{};
  if (j == 0) {
    for (int k = 0; k < 32; ++k) v[k] = 1u << (31 - k);
    return v;
  }
  const SobolDim& d = kSobol[j - 1];
  for (int k = 0; k < d.s; ++k) v[k] = d.m[k] << (31 - k);
  for (int k = d.s; k < 32; ++k) {
    std::uint32_t x = v[k - d.s] ^ (v[k - d.s] >> d.s);
    for (int l = 1; l < d.s; ++l)
      if ((d.a >> (d.s - 1 - l)) & 1u) x ^= v[k - l];
    v[k] = x;
  }
  return v;
}

}  // namespace

SampleMethod parse_sample_method(const std::string& s) {
  for (std::size_t i = 0; i < kMethods.size(); ++i)
    if (s == kMethods[i]) return static_cast<SampleMethod>(i);
  std::string msg = "--sample " + s + ": expected lhs, sobol or random";
  if (const std::string close = closest_match(s, kMethods); !close.empty()) msg += "; did you mean \"" + close + "\"?";
  throw InputError(msg);
}

const char* sample_method_name(SampleMethod m) { return kMethods[static_cast<std::size_t>(m)].c_str(); }

double SampleRange::value(double u) const { return log ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo); }

SampleRange parse_range(const std::string& arg) {
  const std::string ctx = "--range " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(ctx + ": expected PATH=lin(a,b) or PATH=log(a,b)");
  SampleRange r;
  r.path = arg.substr(0, eq);
  const std::string spec = arg.substr(eq + 1);
  const bool lin = spec.rfind("lin(", 0) == 0, lg = spec.rfind("log(", 0) == 0;
  if ((!lin && !lg) || spec.back() != ')') throw InputError(ctx + ": expected lin(a,b) or log(a,b)");
  const std::string inner = spec.substr(4, spec.size() - 5);
  const auto comma = inner.find(',');
  if (comma == std::string::npos || inner.find(',', comma + 1) != std::string::npos)
    throw InputError(ctx + ": expected two arguments, lin(a,b) or log(a,b) (the sample sets the count)");
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(ctx + ": expected a number, found \"" + s + "\"");
    return v;
  };
  r.lo = number(inner.substr(0, comma));
  r.hi = number(inner.substr(comma + 1));
  r.log = lg;
  if (!(r.hi > r.lo)) throw InputError(ctx + ": expected a < b");
  if (lg && !(r.lo > 0)) throw InputError(ctx + ": log(a,b) needs a > 0");
  return r;
}

std::vector<std::vector<double>> unit_sample(SampleMethod m, std::size_t n, std::size_t d, std::uint64_t seed) {
  std::vector<std::vector<double>> out(n, std::vector<double>(d));
  std::uint64_t z = seed;
  switch (m) {
    case SampleMethod::random:
      for (auto& p : out)
        for (auto& u : p) u = uniform(z);
      break;
    case SampleMethod::lhs:
      for (std::size_t j = 0; j < d; ++j) {
        std::vector<std::size_t> cell(n);
        std::iota(cell.begin(), cell.end(), std::size_t{0});
        for (std::size_t i = n; i > 1; --i) std::swap(cell[i - 1], cell[below(z, i)]);  // Fisher–Yates
        for (std::size_t i = 0; i < n; ++i)
          out[i][j] = (static_cast<double>(cell[i]) + uniform(z)) / static_cast<double>(n);
      }
      break;
    case SampleMethod::sobol: {
      if (d > kSobolMaxKeys)
        throw InputError("--sample sobol: at most " + std::to_string(kSobolMaxKeys) + " keys, found " + std::to_string(d));
      if (n > (std::size_t{1} << 32)) throw InputError("--sample sobol: at most 2^32 points");
      for (std::size_t j = 0; j < d; ++j) {
        const auto v = directions(j);
        std::uint32_t x = 0;  // point 0 is the origin; point i by the Gray code of i
        for (std::size_t i = 0; i < n; ++i) {
          if (i > 0) {
            int c = 0;
            for (std::size_t k = i - 1; k & 1u; k >>= 1) ++c;  // trailing ones of i − 1
            x ^= v[c];
          }
          out[i][j] = static_cast<double>(x) * 0x1.0p-32;
        }
      }
      break;
    }
  }
  return out;
}

std::vector<Axis> sample_axes(const std::vector<SampleRange>& keys, SampleMethod m, std::size_t n, std::uint64_t seed,
                              std::vector<std::vector<double>>* unit) {
  const auto u = unit_sample(m, n, keys.size(), seed);
  std::vector<Axis> axes;
  for (std::size_t j = 0; j < keys.size(); ++j) {
    Axis a;
    a.path = keys[j].path;
    a.zipped = true;
    for (std::size_t i = 0; i < n; ++i) a.values.push_back(format_number(keys[j].value(u[i][j])));
    axes.push_back(std::move(a));
  }
  if (unit) *unit = u;
  return axes;
}

std::vector<double> correlation_ratios(const std::vector<std::vector<double>>& unit, const std::vector<double>& y,
                                       int bins) {
  const std::size_t d = unit.empty() ? 0 : unit[0].size();
  std::vector<double> eta(d, std::nan(""));
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < y.size() && i < unit.size(); ++i)
    if (std::isfinite(y[i])) sum += y[i], ++n;
  if (n < 2 || bins < 2) return eta;
  const double mean = sum / static_cast<double>(n);
  double total = 0;
  for (std::size_t i = 0; i < y.size() && i < unit.size(); ++i)
    if (std::isfinite(y[i])) total += (y[i] - mean) * (y[i] - mean);
  if (!(total > 0)) return eta;
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<double> s(static_cast<std::size_t>(bins), 0.0);
    std::vector<std::size_t> c(static_cast<std::size_t>(bins), 0);
    for (std::size_t i = 0; i < y.size() && i < unit.size(); ++i) {
      if (!std::isfinite(y[i])) continue;
      const auto b = static_cast<std::size_t>(std::clamp(static_cast<int>(unit[i][j] * bins), 0, bins - 1));
      s[b] += y[i], ++c[b];
    }
    double between = 0;
    int filled = 0;
    for (int b = 0; b < bins; ++b)
      if (c[static_cast<std::size_t>(b)] > 0) {
        const double mb = s[static_cast<std::size_t>(b)] / static_cast<double>(c[static_cast<std::size_t>(b)]);
        between += static_cast<double>(c[static_cast<std::size_t>(b)]) * (mb - mean) * (mb - mean);
        ++filled;
      }
    if (filled >= 2) eta[j] = between / total;
  }
  return eta;
}

}  // namespace racsim::sweep
