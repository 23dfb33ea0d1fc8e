// The HUD's text: strings queued while the GL part of a frame is drawn, then set with SDL_ttf (DejaVu, in two
// sizes scaled to the image) and blended over the read-back image with a dark outline, so they read on sky
// and facades alike. Internal to pav_view; no SDL in this header.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "trainer/view/hud_style.hpp"

namespace pav::trainer {

class HudText {
 public:
  /// Fonts sized for an image height_px tall; without fonts-dejavu-core none are open and nothing is set.
  HudText(int width_px, int height_px);
  ~HudText();
  HudText(const HudText&) = delete;
  HudText& operator=(const HudText&) = delete;

  bool hasFont() const;
  /// Queues a string centred vertically on y; align -1 left of x, 0 centred on it, +1 right of it.
  void add(int x, int y, std::string s, const HudRgb& c = kHudWhite, bool big = false, int align = -1);
  void clear();
  /// Every queued string over rgb (width * height * 3, top row first), in the order queued.
  void composite(std::vector<std::uint8_t>& rgb);
  /// The width a string sets at (an estimate without a font) and the distance between lines.
  int width(const std::string& s, bool big) const;
  int lineHeight(bool big) const;
  /// Words onto lines no wider than max_px (a word wider than that on a line of its own, cut at the edge).
  std::vector<std::string> wrap(const std::string& s, double max_px, bool big) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::trainer
