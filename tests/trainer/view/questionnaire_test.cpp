// The NASA-TLX questionnaire's pages and keys (no window: the state machine alone).
#include "trainer/view/questionnaire.hpp"

#include <catch2/catch.hpp>

using namespace pav::trainer;
using pav::recordings::kTlxPairs;

TEST_CASE("the TLX questionnaire: ticks of 5 within 0-100, every subscale answered, then the 15 pairs",
          "[unit]") {
  TlxQuestionnaire q(true);
  CHECK(q.rating(0) == 50);
  for (int i = 0; i < 12; ++i) q.press(AnswerKey::kMore);
  CHECK(q.rating(0) == 100);  // clamped at the top
  q.press(AnswerKey::kLess);
  CHECK(q.rating(0) == 95);
  // Down to the last subscale and Enter: the ones skipped over are asked first.
  for (int i = 0; i < 5; ++i) q.press(AnswerKey::kNext);
  CHECK(q.selected() == 5);
  q.press(AnswerKey::kConfirm);
  CHECK_FALSE(q.onPairs());
  CHECK(q.selected() == 1);
  for (int i = 1; i < 5; ++i) q.press(AnswerKey::kConfirm);
  REQUIRE(q.onPairs());
  // Pairs: Right picks the second subscale; Back returns to the pair before.
  q.press(AnswerKey::kMore);
  q.press(AnswerKey::kConfirm);
  CHECK(q.pair() == 1);
  q.press(AnswerKey::kBack);
  CHECK(q.pair() == 0);
  for (std::size_t k = 0; k < kTlxPairs; ++k) q.press(AnswerKey::kConfirm);  // the first of each pair
  REQUIRE(q.done());
  const auto t = q.result();
  // The first of every pair (i, j), i < j: subscale i wins the 5 - i pairs it leads.
  CHECK(t.weights == pav::recordings::TlxWeights{5, 4, 3, 2, 1, 0});
  CHECK(t.ratings == pav::recordings::TlxRatings{95, 50, 50, 50, 50, 50});
  TlxQuestionnaire s(false);
  s.press(AnswerKey::kSkip);
  CHECK(s.done());
  CHECK(s.skipped());
}
