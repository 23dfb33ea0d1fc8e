// The avoidance's params structs describe their members in core's vocabulary (core/param_info.hpp); these are
// its names inside pav::avoidance, which the scenario reader and writer
// (recordings/json/detail/params_json.cpp) use too.
#pragma once

#include "core/param_info.hpp"

namespace pav::avoidance {

using core::kAnyNumber;
using core::kNonNegative;
using core::kPositive;
using core::ParamInfo;
using core::ParamsOf;
using core::Range;
using core::RangeCheck;
using core::Switch;

}  // namespace pav::avoidance
