#include "trainer/view/questionnaire.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pav::trainer {

using recordings::kTlxPairs;
using recordings::kTlxScaleEnds;
using recordings::kTlxScaleNames;
using recordings::kTlxScales;
using recordings::kTlxStep;

TlxQuestionnaire::TlxQuestionnaire(bool weighted, int start_rating) : weighted_(weighted) {
  ratings_.fill(std::clamp(start_rating / kTlxStep * kTlxStep, 0, 100));
}

void TlxQuestionnaire::press(AnswerKey key) {
  if (done_) return;
  if (key == AnswerKey::kSkip) {
    done_ = skipped_ = true;
    return;
  }
  if (pair_ < 0) {
    auto& r = ratings_[selected_];
    switch (key) {
      case AnswerKey::kLess:
      case AnswerKey::kMore:
        r = std::clamp(r + (key == AnswerKey::kMore ? kTlxStep : -kTlxStep), 0, 100);
        rated_[selected_] = true;
        break;
      case AnswerKey::kPrevious:
      case AnswerKey::kBack:
        selected_ = selected_ > 0 ? selected_ - 1 : 0;
        break;
      case AnswerKey::kNext:
        selected_ = std::min(selected_ + 1, kTlxScales - 1);
        break;
      case AnswerKey::kConfirm: {
        rated_[selected_] = true;
        // Every subscale answered before the page is left: the first one not yet rated, else on.
        const auto open = std::find(rated_.begin(), rated_.end(), false);
        if (selected_ + 1 < kTlxScales && !rated_[selected_ + 1]) {
          ++selected_;
        } else if (open != rated_.end()) {
          selected_ = static_cast<std::size_t>(open - rated_.begin());
        } else if (weighted_) {
          pair_ = 0;
          side_ = 0;
        } else {
          done_ = true;
        }
        break;
      }
      default:
        break;
    }
    return;
  }
  switch (key) {
    case AnswerKey::kLess:
      side_ = 0;
      break;
    case AnswerKey::kMore:
      side_ = 1;
      break;
    case AnswerKey::kConfirm: {
      const auto [a, b] = recordings::tlxPairs()[static_cast<std::size_t>(pair_)];
      picks_[static_cast<std::size_t>(pair_)] = side_ == 0 ? a : b;
      side_ = 0;
      if (++pair_ == static_cast<int>(kTlxPairs)) done_ = true;
      break;
    }
    case AnswerKey::kBack:
      --pair_;  // the first pair's back: the ratings again
      side_ = 0;
      break;
    default:
      break;
  }
}

recordings::Tlx TlxQuestionnaire::result() const {
  recordings::Tlx t;
  t.ratings = ratings_;
  if (weighted_) t.weights = recordings::tlxWeights(picks_);
  t.source = "window";
  return t;
}

void TlxQuestionnaire::draw(const std::array<double, 4>& p, double u, HudText& text, const Fill& fill) const {
  const PagePen pen(p, u, text);
  if (pair_ < 0) {
    drawRatings(pen, fill);
  } else if (pair_ < static_cast<int>(kTlxPairs)) {  // past the last pair: answered, nothing to ask
    drawPair(pen, fill);
  }
}

void TlxQuestionnaire::drawRatings(const PagePen& pen, const Fill& fill) const {
  const double x0 = pen.x0, y0 = pen.y0, x1 = pen.x1, y1 = pen.y1, u = pen.u, pad = pen.pad, lh = pen.lh;
  pen.title(std::string("Workload (NASA-TLX)") + (weighted_ ? ", 1 of 2: rate each" : ": rate each"));
  const double top = y0 + pad + 2.0 * lh, foot = y1 - pad - 1.2 * lh;
  const double row = std::max(lh * 1.6, (foot - top) / static_cast<double>(kTlxScales));
  const double bx0 = x0 + pad + 0.3 * (x1 - x0), bx1 = x1 - pad - 3.5 * lh;
  for (std::size_t i = 0; i < kTlxScales; ++i) {
    const double cy = top + (static_cast<double>(i) + 0.5) * row;
    const bool sel = i == selected_;
    if (sel) fill(x0 + 0.5 * pad, cy - 0.5 * row + 1, x1 - 0.5 * pad, cy + 0.5 * row - 1, kHudCyan, 0.15);
    pen.at(x0 + pad, cy - 0.15 * row, kTlxScaleNames[i], sel ? kHudWhite : kHudGrey);
    // The scale: a line with 21 ticks (the middle and the ends taller), the rating as a bar from the left.
    const double ly = cy + 0.05 * row, th = std::max(1.0, std::round(u));
    fill(bx0, ly - th, bx1, ly + th, kHudGrey, 0.9);
    for (int k = 0; k <= 100; k += kTlxStep) {
      const double x = bx0 + (bx1 - bx0) * k / 100.0, h = (k % 50 == 0 ? 0.22 : 0.12) * row;
      fill(x - th, ly - h, x + th, ly + h, kHudGrey, 0.9);
    }
    const double vx = bx0 + (bx1 - bx0) * ratings_[i] / 100.0;
    const HudRgb mark = rated_[i] ? kHudGreen : kHudAmber;
    fill(bx0, ly - 2 * th, vx, ly + 2 * th, mark, 0.8);
    fill(vx - 3 * th, ly - 0.3 * row, vx + 3 * th, ly + 0.3 * row, mark, 1.0);
    pen.at(x1 - pad, cy, std::to_string(ratings_[i]), sel ? kHudWhite : kHudGrey, false, 1);
    if (sel) {
      pen.at(bx0, cy - 0.32 * row, kTlxScaleEnds[i].first, kHudGrey, false, -1);
      pen.at(bx1, cy - 0.32 * row, kTlxScaleEnds[i].second, kHudGrey, false, 1);
    }
  }
  pen.keys("[Left/Right] rate   [Up/Down] subscale   [Enter] next   [Esc] skip");
}

void TlxQuestionnaire::drawPair(const PagePen& pen, const Fill& fill) const {
  const double x0 = pen.x0, y0 = pen.y0, x1 = pen.x1, y1 = pen.y1, pad = pen.pad, lh = pen.lh;
  pen.title("Workload (NASA-TLX), 2 of 2: pair " + std::to_string(pair_ + 1) + " of " +
            std::to_string(kTlxPairs));
  pen.at(0.5 * (x0 + x1), y0 + pad + 2.5 * lh, "Which contributed more to your workload?", kHudWhite, false,
         0);
  const auto [a, b] = recordings::tlxPairs()[static_cast<std::size_t>(pair_)];
  const double cy = 0.5 * (y0 + y1), w = 0.36 * (x1 - x0), h = 3.0 * lh;
  const double mid = 0.5 * (x0 + x1);
  for (int s = 0; s < 2; ++s) {
    const double bx0 = s == 0 ? mid - pad - w : mid + pad, bx1 = bx0 + w;
    const bool hi = s == side_;
    fill(bx0, cy - 0.5 * h, bx1, cy + 0.5 * h, hi ? kHudCyan : kHudGrey, hi ? 0.45 : 0.2);
    pen.at(0.5 * (bx0 + bx1), cy, kTlxScaleNames[static_cast<std::size_t>(s == 0 ? a : b)],
           hi ? kHudWhite : kHudGrey, true, 0);
  }
  pen.keys("[Left/Right] choose   [Enter] confirm   [Backspace] back   [Esc] skip");
}

}  // namespace pav::trainer
