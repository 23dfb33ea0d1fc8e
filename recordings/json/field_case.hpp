// `pavtrainer field` input and output (docs/field-tool.md).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"

namespace pav::recordings {

struct FieldCase {
  avoidance::FieldParams field;
  avoidance::ConverterParams converter;
  Eigen::Vector3d vehicle_velocity_B = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_B;            // relative to the vehicle, body FLU
  std::vector<Eigen::Vector3d> point_velocities_B;  // empty: a static world
};

/// Reads a case. "params" keys as in a scenario's "field"; missing keys keep the paper's simulation values.
FieldCase loadFieldCase(const std::string& path);

struct FieldResult {
  std::vector<avoidance::PointField> points;
  avoidance::CloudField cloud;
  avoidance::Correction correction;
};

/// The result as JSON text: per point potential and force (null where infinite), n_in_soi, force_total,
/// force_capped, control [roll, pitch, thrust].
std::string fieldResultJson(const FieldResult& result);

}  // namespace pav::recordings
