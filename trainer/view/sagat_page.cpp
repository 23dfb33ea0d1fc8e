#include "trainer/view/sagat_page.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "core/units.hpp"

namespace pav::trainer {

using recordings::SagatAnswer;
using recordings::sagatHasBearing;
using recordings::sagatMayBeNone;
using recordings::SagatQuery;

namespace {

constexpr int kHours = 360 / recordings::kSagatClockStep_deg;
constexpr double kStartDistance_m = 20.0;

// The query's top step: the ladder's last, or one past it ("none") when none may be the truth.
std::size_t topStep(SagatQuery q) {
  return recordings::sagatDistanceLadder().size() - (sagatMayBeNone(q) ? 0 : 1);
}

std::string distanceText(std::size_t step) {
  const auto& ladder = recordings::sagatDistanceLadder();
  if (step >= ladder.size()) return hudNumber("none within %g m", recordings::kSagatRange_m);
  return hudNumber("%g m", ladder[step]);
}

std::string hourText(int hour) {
  const std::string side = hour == 0            ? "ahead"
                           : hour == kHours / 2 ? "behind"
                           : hour < kHours / 2  ? "right"
                                                : "left";
  return std::to_string(hour == 0 ? 12 : hour) + " o'clock (" + side + ")";
}

// The first of the texts that is no wider than max_px (the last when none is): small windows get the short
// forms.
std::string fitting(const HudText& text, double max_px, bool big, std::initializer_list<std::string> forms) {
  for (const auto& f : forms)
    if (text.width(f, big) <= max_px) return f;
  return *(forms.end() - 1);
}

void dot(const PageFill& fill, double x, double y, double half, const HudRgb& c, double a) {
  fill(x - half, y - half, x + half, y + half, c, a);
}

// A line of square dots from (xa, ya) to (xb, yb), about `spacing` apart.
void dots(const PageFill& fill, double xa, double ya, double xb, double yb, double half, double spacing,
          const HudRgb& c) {
  const int n = std::max(1, static_cast<int>(std::hypot(xb - xa, yb - ya) / spacing));
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    dot(fill, xa + f * (xb - xa), ya + f * (yb - ya), half, c, 0.95);
  }
}

}  // namespace

SagatPage::SagatPage(const SagatAsk& ask)
    : index_(ask.index), count_(ask.count), t_s_(ask.t_s), queries_(ask.queries) {
  const auto& ladder = recordings::sagatDistanceLadder();
  const auto start = std::lower_bound(ladder.begin(), ladder.end(), kStartDistance_m);
  Choice c;
  c.step = static_cast<std::size_t>(start - ladder.begin());
  choices_.assign(queries_.size(), c);
  answers_.assign(queries_.size(), SagatAnswer{});
}

int SagatPage::hour() const {
  return done() ? 0 : choices_[at_].hour;
}
std::size_t SagatPage::step() const {
  return done() ? 0 : choices_[at_].step;
}

void SagatPage::press(AnswerKey key) {
  if (done()) return;
  const SagatQuery q = queries_[at_];
  Choice& c = choices_[at_];
  switch (key) {
    case AnswerKey::kLess:
    case AnswerKey::kMore:
      if (sagatHasBearing(q)) c.hour = (c.hour + (key == AnswerKey::kMore ? 1 : kHours - 1)) % kHours;
      break;
    case AnswerKey::kPrevious:
      c.step = std::min(c.step + 1, topStep(q));
      break;
    case AnswerKey::kNext:
      c.step = c.step > 0 ? c.step - 1 : 0;
      break;
    case AnswerKey::kConfirm: {
      SagatAnswer& a = answers_[at_];
      const auto& ladder = recordings::sagatDistanceLadder();
      a = SagatAnswer{};
      if (c.step >= ladder.size()) {
        a.kind = SagatAnswer::Kind::kNone;
      } else {
        a.kind = SagatAnswer::Kind::kValue;
        a.distance_m = ladder[c.step];
        if (sagatHasBearing(q)) a.bearing_deg = c.hour * recordings::kSagatClockStep_deg;
      }
      ++at_;
      break;
    }
    case AnswerKey::kBack:
      at_ = at_ > 0 ? at_ - 1 : 0;
      break;
    case AnswerKey::kSkip:
      answers_[at_] = SagatAnswer{};  // "don't know"
      ++at_;
      break;
  }
}

void SagatPage::draw(const std::array<double, 4>& panel, double u, HudText& text,
                     const PageFill& fill) const {
  const PagePen pen(panel, u, text);
  const double x0 = pen.x0, y0 = pen.y0, x1 = pen.x1, y1 = pen.y1, pad = pen.pad, lh = pen.lh;
  const double inner = x1 - x0 - 2 * pad, mid = 0.5 * (x0 + x1);
  const std::string k = std::to_string(index_ + 1), n = std::to_string(count_);
  const std::string title =
      fitting(text, inner, false,
              {"SAGAT probe " + k + " of " + n + hudNumber(" \u2014 simulation frozen at %.1f s", t_s_),
               "SAGAT " + k + "/" + n + hudNumber(" \u2014 frozen at %.1f s", t_s_)});
  pen.title(title);
  if (done()) return;  // answered: nothing more to ask
  const SagatQuery q = queries_[at_];
  const std::string counter =
      "question " + std::to_string(at_ + 1) + " of " + std::to_string(queries_.size());
  if (text.width(title, false) + text.width(counter, false) + 2 * pad <= inner)
    pen.at(x1 - pad, y0 + pad + 0.5 * lh, counter, kHudGrey, false, 1);
  const std::string question = recordings::kSagatQuestions[static_cast<std::size_t>(q)];
  const bool big = text.width(question, true) <= inner;
  const double bh = text.lineHeight(true), qy = y0 + pad + 2.0 * lh + 0.5 * bh;
  pen.at(mid, qy, question, kHudWhite, big, 0);
  const double top = qy + bh, foot = y1 - pad - 1.5 * lh, cy = 0.5 * (top + foot);
  if (sagatHasBearing(q)) {
    drawDial(pen, x0 + 0.3 * (x1 - x0), cy, std::min(0.4 * (foot - top), 0.18 * (x1 - x0)), fill);
    drawDistance(pen, x0 + 0.72 * (x1 - x0), cy, 0.4 * (x1 - x0), fill);
  } else {
    drawDistance(pen, mid, cy, 0.6 * (x1 - x0), fill);
  }
  const std::string hours = sagatHasBearing(q) ? "[Left/Right] hour   " : "",
                    arrows = sagatHasBearing(q) ? "<>^v" : "^v";
  pen.keys(fitting(text, inner, false,
                   {hours + "[Up/Down] distance   [Enter] next   [Backspace] back   [Esc] don't know",
                    (sagatHasBearing(q) ? "[<-/->] hour  " : "") +
                        std::string("[Up/Dn] distance  [Enter] next  [Bksp] back  [Esc] don't know"),
                    "[" + arrows + "] [Enter] [Bksp] [Esc] don't know", "[Esc] don't know"}));
}

// The clock around the vehicle seen from above, nose up: the twelve hours, the chosen one highlighted and
// pointed at from the centre.
void SagatPage::drawDial(const PagePen& pen, double cx, double cy, double r, const PageFill& fill) const {
  const double th = std::max(1.0, std::round(pen.u)), lh = pen.lh;
  const int sel = choices_[at_].hour;
  const auto along = [&](int h, double radius) {
    const double a = h * 2.0 * core::kPi / kHours;
    return std::array<double, 2>{cx + radius * std::sin(a), cy - radius * std::cos(a)};
  };
  for (int k = 0; k < 4 * kHours; ++k) {  // the ring, a dot every quarter hour
    const double a = k * 2.0 * core::kPi / (4 * kHours);
    dot(fill, cx + 0.74 * r * std::sin(a), cy - 0.74 * r * std::cos(a), th, kHudGrey, 0.7);
  }
  const auto tip = along(sel, 0.64 * r), root = along(sel, 0.34 * r);
  dots(fill, root[0], root[1], tip[0], tip[1], 1.5 * th, 3.5 * th, kHudCyan);
  for (int h = 0; h < kHours; ++h) {
    const auto p = along(h, r);
    const bool hi = h == sel;
    fill(p[0] - 0.95 * lh, p[1] - 0.6 * lh, p[0] + 0.95 * lh, p[1] + 0.6 * lh, hi ? kHudCyan : kHudGrey,
         hi ? 0.6 : 0.15);
    pen.at(p[0], p[1], std::to_string(h == 0 ? 12 : h), hi ? kHudWhite : kHudGrey, false, 0);
  }
  // The vehicle, a quad-X: front rotors red (as the scene draws it), an arrow on the nose.
  const double s = 0.2 * r;
  for (const int fx : {-1, 1})
    for (const int fy : {-1, 1}) {
      const HudRgb c = fy < 0 ? HudRgb{220, 80, 70} : kHudWhite;
      dots(fill, cx, cy, cx + fx * s, cy + fy * s, th, 2.5 * th, c);
      dot(fill, cx + fx * s, cy + fy * s, 0.35 * s, c, 0.85);
    }
  dot(fill, cx, cy, 0.25 * s, kHudWhite, 1.0);
  for (int i = 0; i < 5; ++i) {  // the arrow, widening toward its foot
    const double w = (0.06 + 0.07 * i) * s, y = cy - 1.95 * s + 0.12 * s * i;
    fill(cx - w, y, cx + w, y + 0.12 * s, kHudWhite, 0.95);
  }
}

// The answer so far (the hour, the distance) and the ladder of distances with the chosen step lit.
void SagatPage::drawDistance(const PagePen& pen, double cx, double cy, double w, const PageFill& fill) const {
  const SagatQuery q = queries_[at_];
  const Choice& c = choices_[at_];
  const auto& ladder = recordings::sagatDistanceLadder();
  const double lh = pen.lh, bh = pen.text.lineHeight(true);
  const bool none = c.step >= ladder.size();
  if (sagatHasBearing(q))
    pen.at(cx, cy - 2.6 * bh,
           fitting(pen.text, w, false, {"direction  " + hourText(c.hour), hourText(c.hour)}),
           none ? kHudGrey : kHudWhite, false, 0);
  pen.at(cx, cy - 1.2 * bh, q == SagatQuery::kAltitude ? "height" : "distance", kHudGrey, false, 0);
  pen.at(cx, cy, fitting(pen.text, w, true, {distanceText(c.step), none ? "none" : distanceText(c.step)}),
         none ? kHudAmber : kHudWhite, true, 0);
  const std::size_t n = topStep(q) + 1;
  const double bx0 = cx - 0.5 * w, cell = w / static_cast<double>(n), by = cy + 1.2 * bh;
  for (std::size_t i = 0; i < n; ++i) {
    const bool hi = i == c.step, past = i >= ladder.size();
    const double h = (hi ? 0.5 : 0.3) * lh, left = bx0 + static_cast<double>(i) * cell;
    fill(left + 1, by - h, left + cell - 1, by + h,
         hi     ? kHudCyan
         : past ? kHudAmber
                : kHudGrey,
         hi ? 0.95 : 0.4);
  }
  pen.at(bx0, by + 1.1 * lh, distanceText(0), kHudGrey, false, -1);
  pen.at(bx0 + w, by + 1.1 * lh, sagatMayBeNone(q) ? "none" : distanceText(ladder.size() - 1), kHudGrey,
         false, 1);
}

}  // namespace pav::trainer
