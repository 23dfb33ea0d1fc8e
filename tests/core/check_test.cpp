#include "core/check.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>

using Catch::Matchers::Equals;

TEST_CASE("rejectField says FIELD = VALUE: RULE, the value as an ostream prints it or as given", "[unit]") {
  CHECK_THROWS_AS(pav::core::rejectField("mu", 0.1, "must be > 0"), std::invalid_argument);
  CHECK_THROWS_WITH(pav::core::rejectField("field.mu", 0.1, "must be > 0"),
                    Equals("field.mu = 0.1: must be > 0"));
  CHECK_THROWS_WITH(pav::core::rejectField("x", 1e6, "r"), Equals("x = 1e+06: r"));
  CHECK_THROWS_WITH(pav::core::rejectField("x", 1.0 / 3.0, "r"), Equals("x = 0.333333: r"));
  CHECK_THROWS_WITH(pav::core::rejectField("keyframes", "[]", "needs at least one keyframe"),
                    Equals("keyframes = []: needs at least one keyframe"));
  CHECK_THROWS_WITH(pav::core::rejectField("m", std::to_string(16.0), "r"), Equals("m = 16.000000: r"));
}

TEST_CASE("checkField throws only for a bad value", "[unit]") {
  CHECK_NOTHROW(pav::core::checkField(true, "speed", -1.0, "must be > 0"));
  CHECK_THROWS_WITH(pav::core::checkField(false, "speed", -1.0, "must be > 0 m/s"),
                    Equals("speed = -1: must be > 0 m/s"));
}
