// What the window's answer pages share (the NASA-TLX after a flight, trainer/view/questionnaire.hpp; the
// SAGAT probe during one, trainer/view/sagat_page.hpp): the keys and pad buttons they read, and the pen that
// places their text and shapes in a panel scaled to the image. Internal to pav_view; no SDL in this header.
#pragma once

#include <array>
#include <functional>
#include <string>

#include "trainer/view/hud_style.hpp"
#include "trainer/view/hud_text.hpp"

namespace pav::trainer {

/// What a key or a button asks of an answer page (docs/view.md lists each page's keys).
enum class AnswerKey {
  kLess,      // Left / d-pad left: a TLX rating down a tick, the left subscale; a SAGAT hour anticlockwise
  kMore,      // Right / d-pad right: up a tick, the right subscale; an hour clockwise
  kPrevious,  // Up / d-pad up: the subscale above; a SAGAT distance a step farther
  kNext,      // Down / d-pad down: the subscale below; a step nearer
  kConfirm,   // Enter / A: this answer, then the next
  kBack,      // Backspace / B: the previous page or query
  kSkip       // Esc / Guide: the TLX skipped (nothing stored); a SAGAT query "don't know"
};

/// Blends the rectangle (x0, y0)-(x1, y1) in colour c at alpha over the page's image.
using PageFill =
    std::function<void(double x0, double y0, double x1, double y1, const HudRgb& c, double alpha)>;

/// The panel a page is drawn in (x0, y0, x1, y1, pixels), the image's unit (its height / 540), the padding
/// and the line height, and the text its strings are queued on (composited by the caller).
struct PagePen {
  HudText& text;
  double x0, y0, x1, y1, u, pad, lh;
  PagePen(const std::array<double, 4>& panel, double unit_px, HudText& t)
      : text(t),
        x0(panel[0]),
        y0(panel[1]),
        x1(panel[2]),
        y1(panel[3]),
        u(unit_px),
        pad(14 * unit_px),
        lh(static_cast<double>(t.lineHeight(false))) {}
  void at(double x, double y, const std::string& s, const HudRgb& c, bool big = false, int align = -1) const {
    text.add(static_cast<int>(x), static_cast<int>(y), s, c, big, align);
  }
  /// The page's first line, top left.
  void title(const std::string& s) const { at(x0 + pad, y0 + pad + 0.5 * lh, s, kHudCyan); }
  /// The keys' help at the panel's foot.
  void keys(const std::string& s) const { at(0.5 * (x0 + x1), y1 - pad - 0.3 * lh, s, kHudAmber, false, 0); }
};

}  // namespace pav::trainer
