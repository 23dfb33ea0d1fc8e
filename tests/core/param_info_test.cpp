#include "core/param_info.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <vector>

using Catch::Matchers::Equals;

namespace {

struct Params {
  double gain = 1.0;
  Eigen::Vector3d limit{1.0, 2.0, 3.0};
  pav::core::Switch on;
};

template <pav::core::ParamsOf<Params> P, class V>
void visitParams(P&& p, V& v) {
  using pav::core::ParamInfo;
  v(ParamInfo{"gain", "N", pav::core::Range{0.0, 10.0, true, false}, "0 = off"}, p.gain);
  v(ParamInfo{"limit", "m", pav::core::kPositive}, p.limit);
  v(ParamInfo{"on", "", pav::core::kAnyNumber, "true or false"}, p.on);
}

struct Keys {
  std::vector<std::string> keys;
  template <class T>
  void operator()(const pav::core::ParamInfo& i, T&) {
    keys.emplace_back(i.key);
  }
};

}  // namespace

TEST_CASE("Range::rule spells the interval as the messages do", "[unit]") {
  CHECK(pav::core::Range{0.0, 360.0, true, false}.rule() == "must be in (0, 360]");
  CHECK(pav::core::kPositive.rule() == "must be a finite number > 0");
  CHECK(pav::core::kNonNegative.rule() == "must be a finite number >= 0");
  CHECK(pav::core::kAnyNumber.rule() == "must be a finite number");
  CHECK(pav::core::Range{1e-6, 1.0}.rule() == "must be in [1e-06, 1]");
}

TEST_CASE(
    "one visitParams body serves the const and the mutable struct, and RangeCheck names section and key",
    "[unit]") {
  Params p;
  Keys mutable_keys, const_keys;
  visitParams(p, mutable_keys);
  visitParams(static_cast<const Params&>(p), const_keys);
  CHECK(mutable_keys.keys == std::vector<std::string>{"gain", "limit", "on"});
  CHECK(const_keys.keys == mutable_keys.keys);

  const pav::core::RangeCheck check("section");
  CHECK_NOTHROW(visitParams(static_cast<const Params&>(p), check));
  p.gain = 0.0;
  CHECK_THROWS_WITH(visitParams(static_cast<const Params&>(p), check),
                    Equals("section.gain = 0: must be in (0, 10] [N] (0 = off)"));
  p.gain = 1.0;
  p.limit.y() = -2.0;
  CHECK_THROWS_WITH(visitParams(static_cast<const Params&>(p), check),
                    Equals("section.limit[1] = -2: must be a finite number > 0 [m]"));
}
