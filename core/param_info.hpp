// A parameter described once (in the style of Drake's Serialize): its file key, unit and admissible range.
// A params struct lists its members with visitParams(); validate() checks the ranges from that list, and the
// file readers and writers (recordings/json/detail/params_json.cpp) take keys and ranges from it too, so a
// parameter added to the list is read, written and checked alike.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "core/check.hpp"

namespace pav::core {

/// An interval of admissible values; always finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// As a rule for messages: "must be a finite number > 0", "must be in (0, 360]". Bounds as shown() prints
  /// them: "360", "0.5", "1e-06" (a fixed format would print 1e-6 as 0).
  std::string rule() const {
    const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
    if (no_lo && no_hi) return "must be a finite number";
    if (no_hi) return std::string("must be a finite number ") + (lo_open ? "> " : ">= ") + shown(lo);
    if (no_lo) return std::string("must be a finite number ") + (hi_open ? "< " : "<= ") + shown(hi);
    return std::string("must be in ") + (lo_open ? "(" : "[") + shown(lo) + ", " + shown(hi) +
           (hi_open ? ")" : "]");
  }
};

inline constexpr Range kAnyNumber{};
inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};

/// An on/off member of a params struct (read and written as true or false; ranges do not apply).
struct Switch {
  bool on = true;
};

/// A member kept in radians and described in degrees (max_tilt_deg): the visitor converts. D is double or
/// const double.
template <class D>
struct Degrees {
  D& rad;
};

/// What a visitor of a params struct learns about a member besides its value. A vector's range holds for
/// each component.
struct ParamInfo {
  const char* key;   // the key in scenario files and session headers
  const char* unit;  // "" where there is none
  Range range;
  const char* note = "";  // what the rule means, for the message ("0 = off")
};

/// P is the params struct T, const or not, as a forwarding reference deduces it: one visitParams body serves
/// reading and writing (and a temporary),
///   template <ParamsOf<FieldParams> P, class V> void visitParams(P&& p, V& v);
template <class P, class T>
concept ParamsOf = std::is_same_v<std::remove_cvref_t<P>, T>;

/// A visitor that checks every listed member against its range and throws std::invalid_argument
/// "SECTION.KEY = VALUE: RULE" (a vector's component as KEY[i]) for the first that fails. Members that are
/// not numbers (enums) have nothing to check.
class RangeCheck {
 public:
  explicit RangeCheck(const char* section) : section_(section) {}
  void operator()(const ParamInfo& i, double v) const {
    if (!i.range.contains(v)) fail(i.key, v, i);
  }
  void operator()(const ParamInfo& i, const Eigen::Vector3d& v) const {
    for (int k = 0; k < 3; ++k) {
      if (!i.range.contains(v[k])) fail(std::string(i.key) + "[" + std::to_string(k) + "]", v[k], i);
    }
  }
  void operator()(const ParamInfo&, const Switch&) const {}
  template <class Enum>
  void operator()(const ParamInfo&, const Enum&) const {
    static_assert(std::is_enum_v<Enum>, "a listed member is a number, a vector or an enum");
  }

 private:
  [[noreturn]] void fail(const std::string& key, double v, const ParamInfo& i) const {
    const std::string unit = *i.unit ? std::string(" [") + i.unit + "]" : std::string();
    const std::string note = *i.note ? std::string(" (") + i.note + ")" : std::string();
    rejectField(section_ + ("." + key), v, i.range.rule() + unit + note);
  }
  std::string section_;
};

}  // namespace pav::core
