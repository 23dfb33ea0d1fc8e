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
#include "trainer/view/hud_style.hpp"
#include "trainer/view/hud_text.hpp"

namespace pav::trainer {

/// What a key or a button asks of the questionnaire (docs/view.md lists the keys).
enum class AnswerKey {
  kLess,      // Left / d-pad left: the rating down a tick; in a pair, the left subscale
  kMore,      // Right / d-pad right: up a tick; the right subscale
  kPrevious,  // Up / d-pad up: the subscale above
  kNext,      // Down / d-pad down: the subscale below
  kConfirm,   // Enter / A: this subscale's rating (then the next), this pair's pick
  kBack,      // Backspace / B: the previous page
  kSkip       // Esc / Guide: no answer stored
};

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
  using Fill = std::function<void(double x0, double y0, double x1, double y1, const HudRgb& c, double alpha)>;
  void draw(const std::array<double, 4>& panel, double unit_px, HudText& text, const Fill& fill) const;

 private:
  struct Pen;  // the panel, its padding and line height, the text
  void drawRatings(const Pen& pen, const Fill& fill) const;
  void drawPair(const Pen& pen, const Fill& fill) const;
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
