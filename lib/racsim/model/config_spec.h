#pragma once
// What a configuration field accepts: unit, range, and whether infinity is a
// legal value. Config structs describe their keys with it in their visit()
// functions; the YAML reader enforces it and the key lister documents it.

#include <limits>
#include <string>
#include <vector>

namespace racsim {

/// How an event changes a plant parameter p: p := v, p *= v, p += v.
enum class ParamOp { set, scale, add };
inline void apply_op(double& p, ParamOp op, double v) {
  if (op == ParamOp::set) p = v;
  else if (op == ParamOp::scale) p *= v;
  else p += v;
}

struct Spec {
  const char* unit = "";
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool allow_inf = false;
  std::vector<std::string> choices;  ///< for strings: the allowed values (empty = any)

  static Spec any(const char* unit = "") {
    Spec s;
    s.unit = unit;
    return s;
  }
  static Spec positive(const char* unit = "") {
    Spec s = any(unit);
    s.min = 0;
    s.min_exclusive = true;
    return s;
  }
  static Spec nonnegative(const char* unit = "") {
    Spec s = any(unit);
    s.min = 0;
    return s;
  }
  static Spec one_of(std::vector<std::string> c) {
    Spec s;
    s.choices = std::move(c);
    return s;
  }
  Spec& inf_allowed() {
    allow_inf = true;
    return *this;
  }
  Spec& at_most(double m) {
    max = m;
    return *this;
  }
};

}  // namespace racsim
