// pavtrainer view: what the scenario's left camera sees from a pose, as a framed PNG (a look at a city).
#include <cmath>
#include <cstdio>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/render/camera_view.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/world/world.hpp"

namespace pav::cli {
namespace {

struct ViewOptions {
  std::string scenario, png;
  std::vector<double> position;  // empty: the scenario's initial position
  double yaw_deg = 0.0, t_s = 0.0;
};

int view(ViewOptions o) {
  o.scenario = trainer::resolveDataFile("--scenario", o.scenario, "scenarios");
  checkFiles({{"--scenario", o.scenario}}, {{"--png", o.png, recordings::OutputKind::kDerived}});
  const auto sc = recordings::loadScenario(o.scenario);
  Eigen::Vector3d p = sc.initial_position_W;
  if (!o.position.empty()) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(o.position[i]) || std::abs(o.position[i]) > 1e6)
        throw recordings::ConfigError("--position", std::to_string(i), std::to_string(o.position[i]),
                                      "must be finite, within 1e6 m");
    }
    p = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]);
  }
  if (!std::isfinite(o.yaw_deg))
    throw recordings::ConfigError("--yaw", "", std::to_string(o.yaw_deg), "must be finite");
  if (!(o.t_s >= 0.0 && o.t_s <= recordings::kMaxDuration_s))
    throw recordings::ConfigError("--t", "", std::to_string(o.t_s), "must be in [0, 86400] s");
  const auto world = trainer::buildWorld(sc);
  char title[256];
  std::snprintf(title, sizeof title,
                "%s: left camera at (%.0f, %.0f, %.0f) m, heading %.0f deg ENU, t = %.1f s", sc.name.c_str(),
                p.x(), p.y(), p.z(), o.yaw_deg, o.t_s);
  trainer::writeCameraView(sc, world, p, o.yaw_deg * M_PI / 180.0, o.t_s, title, o.png);
  std::printf("view         %s (%zu objects, %zu buildings)\n", o.png.c_str(), world.objects.size(),
              world.n_buildings);
  return 0;
}

}  // namespace

Command addViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  auto* c = app.add_subcommand("view", "what the scenario's left camera sees from a pose, as a PNG");
  c->add_option("--scenario", o->scenario, "scenario JSON, or a built-in name")->required();
  c->add_option("--png", o->png, "the framed picture")->required();
  c->add_option("--position", o->position, "x y z of the vehicle (m, ENU; default: the scenario's start)")
      ->expected(3);
  c->add_option("--yaw", o->yaw_deg, "heading (deg, ENU: 0 = +x, 90 = +y)");
  c->add_option("--t", o->t_s, "time (s): where moving obstacles are");
  return {c, [o] { return view(*o); }};
}

}  // namespace pav::cli
