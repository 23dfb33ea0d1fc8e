// The NASA-TLX in the window after a flight (fly --view --tlx): the six subscales on 21-tick scales (0-100 in
// steps of 5), then, for the weighted TLX, the 15 pairwise comparisons ("which contributed more to your
// workload?"). A state machine fed by the window's keys and pad buttons, and its drawing over the flight's
// last frame. No SDL in this header.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>

#include "recordings/session/tlx.hpp"
#include "trainer/view/answer_page.hpp"
#include "trainer/view/hud_text.hpp"

namespace pav::trainer {

class TlxQuestionnaire {
 public:
  explicit TlxQuestionnaire(bool weighted, int start_rating = 50);
  void press(AnswerKey key);
  bool done() const { return done_; }
  bool skipped() const { return skipped_; }
  /// The answers (weights when the pairs were answered); only once done() and not skipped().
  recordings::Tlx result() const;

  /// Where it is: the ratings page (selected subscale) or pair k (its highlighted side, 0 left 1 right).
  bool onPairs() const { return pair_ >= 0; }
  std::size_t selected() const { return selected_; }
  int pair() const { return pair_; }
  int rating(std::size_t scale) const { return ratings_[scale]; }

  /// Draws the page inside the panel (x0, y0, x1, y1) of a W x H image: fill blends a rectangle, the text
  /// goes to text (composited by the caller).
  using Fill = PageFill;
  void draw(const std::array<double, 4>& panel, double unit_px, HudText& text, const Fill& fill) const;

 private:
  void drawRatings(const PagePen& pen, const Fill& fill) const;
  void drawPair(const PagePen& pen, const Fill& fill) const;
  bool weighted_;
  recordings::TlxRatings ratings_{};
  std::array<bool, recordings::kTlxScales> rated_{};
  std::array<int, recordings::kTlxPairs> picks_{};
  std::size_t selected_ = 0;
  int pair_ = -1;  // -1: the ratings page
  int side_ = 0;   // the pair's highlighted side
  bool done_ = false, skipped_ = false;
};

}  // namespace pav::trainer
