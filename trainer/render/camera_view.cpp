#include "trainer/render/camera_view.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/render/gl/scene.hpp"

namespace pav::trainer {

void writeCameraView(const recordings::Scenario& sc, const World& world, const Eigen::Vector3d& p_W,
                     double yaw_rad, double t_s, const std::string& title, const std::string& png_path) {
  const auto& rig = sc.sensor.rig;
  Renderer renderer(rig.camera, renderOptions(sc));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = p_W;
  X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EyeImage image;
  renderer.render(sceneAt(sc, world, t_s), X_WB * rig.X_BL(), image, false, false);
  const int w = image.width, h = image.height;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < image.grey.size(); ++i)
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = image.grey[i];
  // The axes: the angle off the optical axis of each pixel column / row at the image's centre line.
  const double fx = rig.camera.fx();
  const double ax0 = std::atan2(-rig.camera.cx() - 0.5, fx) * 180.0 / M_PI;
  const double ax1 = std::atan2(w - rig.camera.cx() - 0.5, fx) * 180.0 / M_PI;
  const double ay0 = std::atan2(-(h - rig.camera.cy() - 0.5), fx) * 180.0 / M_PI;
  const double ay1 = std::atan2(rig.camera.cy() + 0.5, fx) * 180.0 / M_PI;
  ColourBar bar;
  bar.label = "grey level";
  for (int k = 0; k < 256; ++k) {
    const auto g = static_cast<std::uint8_t>(k);
    bar.ramp.push_back({g, g, g});
  }
  bar.ticks = {{0.0, "0"}, {0.5, "128"}, {1.0, "255"}};
  int out_w = 0, out_h = 0;
  const auto fig = renderImagePlot(title, rgb, w, h, 1, ax0, ax1, ay0, ay1,
                                   "horizontal angle from the optical axis (deg, right +)",
                                   "vertical angle (deg, up +)", bar, out_w, out_h);
  writeRgbPng(png_path, fig, out_w, out_h);
}

}  // namespace pav::trainer
