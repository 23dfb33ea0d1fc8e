// The Foxglove message schemas a session's MCAP uses (https://github.com/foxglove/foxglove-sdk, the
// jsonschema forms), written for the "json" message encoding, and the JSON of their messages: what Foxglove
// and Lichtblick recognise by schema name (their 3-D panel draws SceneUpdate, FrameTransform, PoseInFrame,
// PointCloud; the Log panel foxglove.Log). Only the fields the trainer writes are described beyond their
// type; every field the Foxglove schema requires is written.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "recordings/mcap/json_text.hpp"

namespace pav::trainer::foxglove {

/// The jsonschema text of foxglove.NAME (FrameTransform, PoseInFrame, SceneUpdate, PointCloud, Log).
std::string schema(const std::string& name);

using Rgba = std::array<double, 4>;

/// A pose: position and orientation of a primitive in its entity's frame.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

struct Cube {
  Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  Rgba color{0.5, 0.5, 0.5, 1.0};
};

/// A line strip (type 0), loop (1) or list (2), thickness in m.
struct Line {
  int type = 0;
  std::vector<Eigen::Vector3d> points;
  double thickness = 0.1;
  Rgba color{1.0, 1.0, 1.0, 1.0};
};

/// A triangle list: every three points one triangle.
struct Triangles {
  std::vector<Eigen::Vector3d> points;
  Rgba color{0.5, 0.5, 0.5, 1.0};
};

/// An arrow along its pose's +x, from the pose's origin.
struct Arrow {
  Pose pose;
  double shaft_length = 1.0, shaft_diameter = 0.05, head_length = 0.2, head_diameter = 0.12;
  Rgba color{1.0, 0.5, 0.0, 1.0};
};

/// A foxglove.SceneEntity: primitives in frame_id, replacing any earlier entity of the same id.
struct Entity {
  std::string id, frame_id = "world";
  bool frame_locked = false;
  std::vector<std::pair<std::string, std::string>> metadata{};
  std::vector<Cube> cubes{};
  std::vector<Line> lines{};
  std::vector<Triangles> triangles{};
  std::vector<Arrow> arrows{};
};

/// {"sec":S,"nsec":N} of a time in ns.
void time(mcap::JsonText& w, std::uint64_t ns);
void vector3(mcap::JsonText& w, const Eigen::Vector3d& v);
void quaternion(mcap::JsonText& w, const Eigen::Quaterniond& q);
void pose(mcap::JsonText& w, const Pose& p);

/// foxglove.FrameTransform parent -> child at ns.
std::string frameTransform(std::uint64_t ns, const std::string& parent, const std::string& child,
                           const Pose& child_in_parent);
/// foxglove.PoseInFrame.
std::string poseInFrame(std::uint64_t ns, const std::string& frame_id, const Pose& p);
/// foxglove.SceneUpdate of entities at ns (no deletions).
std::string sceneUpdate(std::uint64_t ns, const std::vector<Entity>& entities);
/// foxglove.PointCloud of points (x, y, z as float32, 12 bytes a point) in frame_id.
std::string pointCloud(std::uint64_t ns, const std::string& frame_id,
                       const std::vector<Eigen::Vector3d>& points);
/// foxglove.Log: level 2 INFO, 3 WARNING, 4 ERROR.
std::string log(std::uint64_t ns, int level, const std::string& message, const std::string& name);

/// Standard base64 (RFC 4648, padded): how JSON carries a bytes field.
std::string base64(const std::string& bytes);

}  // namespace pav::trainer::foxglove
