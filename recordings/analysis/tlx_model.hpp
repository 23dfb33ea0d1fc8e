// The NASA-TLX a simulated participant answers (docs/studies.md, "The simulated participants' answers"):
// ratings from the session's own measures (the assist's share of the command, time near obstacles and in
// the field, stick activity and reversals, collisions, disagreement with the assist), a bias per participant
// and a noise per session, both seeded; weights from pairwise picks of the bigger (biased) rating. The same
// inputs give the same answers, bit for bit.
#pragma once

#include <cstdint>
#include <string>

#include "recordings/session/session.hpp"

namespace pav::recordings {

struct TlxModelInput {
  std::string participant;         // the participant's id: their bias (the same in all their sessions)
  std::uint64_t session_seed = 0;  // the session's noise (fly's participant seed)
  std::string condition, task;     // mixed into the session's noise: each cell its own draw
  bool weighted = false;           // answer the 15 pairs too
};

/// The measures the ratings are computed from, each in [0, 1] (docs/studies.md gives their definitions).
struct TlxDrivers {
  double assist = 0, near = 0, field = 0, stick = 0, reversals = 0, collisions = 0, disagreement = 0;
};
TlxDrivers tlxDrivers(const Summary& summary);

/// The six ratings before noise and rounding (each may leave [0, 100]; the answer is clamped).
TlxRatings tlxBaseRatings(const TlxDrivers& d);

/// The answers: base + participant bias (N(0, 8) per subscale) + session noise (N(0, 4)), rounded to the
/// nearest tick of 5 and clamped to [0, 100]; source "model".
Tlx simulatedTlx(const Summary& summary, const TlxModelInput& in);

}  // namespace pav::recordings
