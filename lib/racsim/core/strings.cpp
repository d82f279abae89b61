#include "racsim/core/strings.h"

#include <sstream>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace racsim {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps of neighbours
  // ("nmae" is one edit from "name").
  std::vector<std::size_t> pprev(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], pprev[j - 2] + 1);
    }
    std::swap(pprev, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string format_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[400];
  // The fewest digits p for which "%.pg" reads back as x. No string of fewer digits than the
  // shortest round trip (std::to_chars: N digits) reads back, so p >= N: try N first (almost
  // always p), then count up as before. One snprintf in place of up to 17 (a million-row CSV
  // has twenty million numbers: docs/scale.md).
  int first = 1;
  {
    char sci[64];
    const auto r = std::to_chars(sci, sci + sizeof sci, x, std::chars_format::scientific);
    int digits = 0;
    for (const char* c = sci; c < r.ptr && *c != 'e'; ++c) digits += *c >= '0' && *c <= '9';
    first = std::clamp(digits, 1, 17);
  }
  for (int prec = first; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  // Plain decimals for everyday magnitudes (10, not 1e+01), when as short.
  const double ax = std::fabs(x);
  if (std::strchr(buf, 'e') && ax >= 1e-4 && ax < 1e15) {
    char fixed[400];
    for (int d = 0; d <= 20; ++d) {
      std::snprintf(fixed, sizeof fixed, "%.*f", d, x);
      if (std::strtod(fixed, nullptr) == x) {
        if (std::strlen(fixed) <= std::strlen(buf) + 2) return fixed;
        break;
      }
    }
  }
  return buf;
}

std::string format_short(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string format_vector(const double* v, int n, int prec) {
  std::ostringstream os;
  os.precision(prec);
  os << "[";
  for (int i = 0; i < n; ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

std::string byte_size_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  return (u == 0 ? std::to_string(static_cast<long long>(bytes)) : format_short(bytes, 3)) + " " + units[u];
}

}  // namespace racsim
