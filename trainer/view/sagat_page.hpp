// The SAGAT probe in the window (fly --view --sagat; docs/view.md, "The SAGAT freeze"): the simulation is
// frozen and the scene hidden while the pilot answers, from memory, one query at a time: where the nearest
// obstacle or aircraft is (a clock hour around the nose, and a distance from the ladder, or "none within
// 1000 m"), how far the next gate is, how high they are. A state machine fed by the window's keys and pad
// buttons, and its drawing. It keeps the probe's numbers and queries, never its truth. No SDL in this header.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "recordings/session/sagat.hpp"
#include "trainer/session/sagat_probes.hpp"
#include "trainer/view/answer_page.hpp"
#include "trainer/view/hud_text.hpp"

namespace pav::trainer {

class SagatPage {
 public:
  /// Every query starts at 12 o'clock and 20 m.
  explicit SagatPage(const SagatAsk& ask);
  void press(AnswerKey key);
  /// Past the last query (at once when there is none).
  bool done() const { return at_ >= queries_.size(); }
  /// One per query, in order: what was confirmed, kUnknown for "don't know" and for a query not yet answered.
  const std::vector<recordings::SagatAnswer>& answers() const { return answers_; }

  /// The query asked now (0-based; queries().size() once done), its clock hour (0 = 12 o'clock, clockwise)
  /// and its distance step: an index of recordings::sagatDistanceLadder(), one past its top for "none".
  std::size_t current() const { return at_; }
  const std::vector<recordings::SagatQuery>& queries() const { return queries_; }
  int hour() const;
  std::size_t step() const;

  /// Draws the current query inside the panel (x0, y0, x1, y1): fill blends a rectangle, the text goes to
  /// text (composited by the caller).
  void draw(const std::array<double, 4>& panel, double unit_px, HudText& text, const PageFill& fill) const;

 private:
  struct Choice {
    int hour = 0;
    std::size_t step = 0;
  };
  void drawDial(const PagePen& pen, double cx, double cy, double r, const PageFill& fill) const;
  void drawDistance(const PagePen& pen, double cx, double cy, double w, const PageFill& fill) const;
  int index_ = 0, count_ = 0;
  double t_s_ = 0.0;
  std::vector<recordings::SagatQuery> queries_;
  std::vector<Choice> choices_;  // each query's selection, kept when the pilot goes back to it
  std::vector<recordings::SagatAnswer> answers_;
  std::size_t at_ = 0;
};

}  // namespace pav::trainer
