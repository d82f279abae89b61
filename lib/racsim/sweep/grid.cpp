#include "racsim/sweep/grid.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/sim/noise.h"

namespace racsim::sweep {

namespace {

double number(const std::string& s, const std::string& context) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(context + ": expected a number, found \"" + s + "\"");
  return v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(trim(item));
  return out;
}

}  // namespace

namespace {
std::string too_many(const std::string& context, double n, std::size_t max) {
  return context + ": " + format_short(n, 3) + " runs, more than the limit of " + std::to_string(max) +
         " (raise it with --max-runs N)";
}
}  // namespace

std::vector<std::string> expand_values(const std::string& spec, const std::string& context, std::size_t max_values) {
  const std::string s = trim(spec);
  for (const char* fn : {"lin", "log"}) {
    const std::string head = std::string(fn) + "(";
    if (s.rfind(head, 0) != 0) continue;
    if (s.back() != ')') throw InputError(context + ": expected " + head + "a,b,n)");
    const auto args = split(s.substr(head.size(), s.size() - head.size() - 1), ',');
    if (args.size() != 3) throw InputError(context + ": expected " + head + "a,b,n) with three arguments");
    const double a = number(args[0], context), b = number(args[1], context), nd = number(args[2], context);
    if (!(nd >= 1) || nd != std::floor(nd)) throw InputError(context + ": n must be a positive integer");
    if (nd > static_cast<double>(max_values)) throw InputError(too_many(context + " " + s, nd, max_values));
    const long n = std::lround(nd);
    const bool lg = std::string(fn) == "log";
    if (lg && (a <= 0 || b <= 0)) throw InputError(context + ": log(a,b,n) needs a, b > 0");
    std::vector<std::string> out;
    for (long k = 0; k < n; ++k) {
      const double f = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
      double v = lg ? std::pow(10.0, std::log10(a) + f * (std::log10(b) - std::log10(a))) : a + f * (b - a);
      if (k == n - 1) v = b;  // the end points exactly
      if (k == 0) v = a;
      // 12 significant digits: 10, not 9.999999999999998; 0.3, not 0.30000000000000004.
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.12g", v);
      out.push_back(format_number(std::strtod(buf, nullptr)));
    }
    return out;
  }
  // A list: inside [] or {} commas belong to the value ("[400, 150],[600, 225]").
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  if (out.size() > max_values) throw InputError(too_many(context, static_cast<double>(out.size()), max_values));
  for (const auto& v : out)
    if (v.empty()) throw InputError(context + ": empty value in the list");
  return out;
}

Axis parse_axis(const std::string& arg, bool zipped, std::size_t max_values) {
  const std::string opt = zipped ? "--zip " : "--grid ";
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(opt + arg + ": expected PATH=VALUES, e.g. controller.adaptation.P=lin(5,40,8)");
  Axis a;
  a.path = trim(arg.substr(0, eq));
  a.values = expand_values(arg.substr(eq + 1), opt + a.path, max_values);
  a.zipped = zipped;
  return a;
}

namespace {
// How many values "PATH=SPEC" stands for, without expanding it (0 when it does not parse: the
// expansion then says why): n of lin/log, the top-level items of a list.
double value_count(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos) return 0;
  const std::string s = trim(arg.substr(eq + 1));
  for (const char* fn : {"lin(", "log("}) {
    if (s.rfind(fn, 0) != 0 || s.back() != ')') continue;
    const auto args = split(s.substr(4, s.size() - 5), ',');
    if (args.size() != 3) return 0;
    char* end = nullptr;
    const double n = std::strtod(args[2].c_str(), &end);
    return *end == '\0' && n >= 1 && std::isfinite(n) ? n : 0;
  }
  double n = 1;
  int depth = 0;
  for (char c : s) {
    depth += (c == '[' || c == '{') - (c == ']' || c == '}');
    n += c == ',' && depth == 0;
  }
  return n;
}
}  // namespace

Grid parse_grid(const std::vector<std::string>& grids, const std::vector<std::string>& zips, std::size_t max_runs) {
  // The product first, from the counts: two axes of 10^6 values are refused before either is expanded.
  double runs = 1, zip = 0;
  for (const auto& g : grids) {
    if (value_count(g) > static_cast<double>(max_runs)) parse_axis(g, false, max_runs);  // refused at the axis
    runs *= std::max(1.0, value_count(g));
  }
  for (const auto& z : zips) {
    if (value_count(z) > static_cast<double>(max_runs)) parse_axis(z, true, max_runs);
    zip = std::max(zip, value_count(z));
  }
  if (zip > 0) runs *= zip;
  if (runs > static_cast<double>(max_runs)) throw InputError(too_many("sweep: the grid", runs, max_runs));
  std::vector<Axis> axes;
  for (const auto& g : grids) axes.push_back(parse_axis(g, false, max_runs));
  for (const auto& z : zips) axes.push_back(parse_axis(z, true, max_runs));
  return Grid(axes, max_runs);
}

Grid::Grid(std::vector<Axis> axes, std::size_t max_runs) : axes_(std::move(axes)) {
  std::size_t zip_len = 0;
  bool have_zip = false;
  for (const auto& a : axes_) {
    if (a.values.empty()) throw InputError("sweep axis " + a.path + ": no values");
    for (const auto& b : axes_)
      if (&a != &b && a.path == b.path) throw InputError("sweep: " + a.path + " is swept twice");
    if (!a.zipped) continue;
    if (have_zip && a.values.size() != zip_len)
      throw InputError("--zip " + a.path + ": " + std::to_string(a.values.size()) + " values, the other --zip axes have " +
                       std::to_string(zip_len));
    zip_len = a.values.size();
    have_zip = true;
  }
  // Dimensions: each --grid axis, then the zipped group as one.
  for (const auto& a : axes_)
    if (!a.zipped) dims_.push_back(a.values.size());
  const int zip_dim = static_cast<int>(dims_.size());
  if (have_zip) dims_.push_back(zip_len);
  int g = 0;
  for (const auto& a : axes_) dim_of_axis_.push_back(a.zipped ? zip_dim : g++);
  double runs = 1;  // in double: the product of many axes overflows no counter
  for (auto d : dims_) runs *= static_cast<double>(d);
  if (runs > static_cast<double>(max_runs)) throw InputError(too_many("sweep: the grid", runs, max_runs));
  for (auto d : dims_) size_ *= d;
}

std::vector<std::string> Grid::values(std::size_t i) const {
  // Mixed radix, last dimension fastest.
  std::vector<std::size_t> idx(dims_.size());
  for (std::size_t d = dims_.size(); d-- > 0;) {
    idx[d] = i % dims_[d];
    i /= dims_[d];
  }
  std::vector<std::string> out;
  for (std::size_t k = 0; k < axes_.size(); ++k) out.push_back(axes_[k].values[idx[static_cast<std::size_t>(dim_of_axis_[k])]]);
  return out;
}

std::vector<std::string> Grid::assignments(std::size_t i) const {
  const auto v = values(i);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < axes_.size(); ++k) out.push_back(axes_[k].path + "=" + v[k]);
  return out;
}

std::string Grid::canonical() const {
  std::string s;
  for (const auto& a : axes_) s += (a.zipped ? "zip " : "grid ") + a.path + "=" + join(a.values, ",") + "\n";
  return s;
}

RunList shard_indices(std::size_t total, int i, int n) {
  const auto first = static_cast<std::size_t>(i - 1), step = static_cast<std::size_t>(n);
  return RunList(first, step, first < total ? (total - first + step - 1) / step : 0);
}

std::pair<int, int> parse_shard(const std::string& s) {
  // Exactly "i/N": digits, one slash, digits (not 1/2/3, 1/2/ or +1/2), each at most 9 digits.
  const auto slash = s.find('/');
  auto whole = [](const std::string& d) {
    return !d.empty() && d.size() <= 9 && d.find_first_not_of("0123456789") == std::string::npos;
  };
  if (slash != std::string::npos && whole(s.substr(0, slash)) && whole(s.substr(slash + 1))) {
    const int i = std::stoi(s.substr(0, slash)), n = std::stoi(s.substr(slash + 1));
    if (n >= 1 && i >= 1 && i <= n) return {i, n};
  }
  throw InputError("--shard " + s + ": expected i/N with 1 <= i <= N, e.g. 2/8");
}

std::uint64_t derived_seed(std::uint64_t base, std::size_t i) {
  std::uint64_t z = base + static_cast<std::uint64_t>(i);
  return sim::NoiseStream::splitmix64(z);
}

}  // namespace racsim::sweep
