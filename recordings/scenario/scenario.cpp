#include "recordings/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pav::recordings {

double filterMargin_m(const Scenario& s) {
  const double lattice = s.city.empty() ? 0.0 : s.city.point_spacing_m / std::sqrt(2.0);
  return std::max(s.filter.margin_m, lattice);
}

std::string filterSpacingWarning(const Scenario& s) {
  if (s.assist_mode != avoidance::AssistMode::kFilter || filterMargin_m(s) <= s.filter.margin_m) return "";
  std::ostringstream o;
  o << "city.points.spacing = " << s.city.point_spacing_m
    << ": coarser than assist.margin = " << s.filter.margin_m
    << " m covers (spacing <= margin x sqrt 2 = " << avoidance::maxSpacingFor(s.filter)
    << " m); the filter keeps " << filterMargin_m(s) << " m from the samples instead (docs/field.md)";
  return o.str();
}

std::string sensorTypeName(SensorSpec::Type type) {
  switch (type) {
    case SensorSpec::Type::kStereo:
      return "stereo";
    case SensorSpec::Type::kDepth:
      return "depth";
    case SensorSpec::Type::kPoints:
      break;
  }
  return "points";
}

}  // namespace pav::recordings
