// tests/rl/test_validation.cpp — rl/validation.h's rule for the best checkpoint
// (docs/training.md "Validation and the best checkpoint") and its checkpoint part.
#include <gtest/gtest.h>

#include "rl/validation.h"

namespace skyisle::rl {
namespace {

ValidationResult val(int episode, int wins, int captures, int missions = 10) {
  ValidationResult r;
  r.episode = episode;
  r.missions = missions;
  r.wins = wins;
  r.captures = captures;
  return r;
}

TEST(Validation, BestIsTheHighestWinRateThenCaptureRateThenTheEarlier) {
  EXPECT_TRUE(better_validation(val(20, 3, 0), val(10, 2, 9)));   // win rate first
  EXPECT_FALSE(better_validation(val(20, 2, 9), val(10, 3, 0)));
  EXPECT_TRUE(better_validation(val(20, 3, 5), val(10, 3, 4)));   // equal wins: capture rate
  EXPECT_FALSE(better_validation(val(20, 3, 4), val(10, 3, 4)));  // equal both: the earlier stays
  EXPECT_FALSE(better_validation(val(20, 6, 8, 20), val(10, 3, 4)));  // equal rates over other counts
  // validate_best = captures: capture rate first, then win rate, then the earlier.
  EXPECT_TRUE(better_validation(val(20, 2, 9), val(10, 3, 0), true));
  EXPECT_FALSE(better_validation(val(20, 3, 0), val(10, 2, 9), true));
  EXPECT_TRUE(better_validation(val(20, 6, 4), val(10, 5, 4), true));   // equal captures: win rate
  EXPECT_FALSE(better_validation(val(20, 5, 4), val(10, 5, 4), true));  // equal both: the earlier stays
  BestValidation best;
  EXPECT_FALSE(best.has_best());
  const ValidationResult seq[] = {val(2, 0, 1), val(4, 1, 0), val(6, 1, 2), val(8, 1, 2), val(10, 0, 9)};
  for (const ValidationResult& r : seq) best.offer(r);
  ASSERT_TRUE(best.has_best());
  EXPECT_EQ(best.best().episode, 6);
  SafetensorsWriter w;
  best.save(w);
  BestValidation back;
  back.load(SafetensorsFile::parse(w.serialize(), "mem"), "mem");
  EXPECT_EQ(back.best().episode, 6);
  EXPECT_FALSE(back.offer(val(12, 1, 2)));
  EXPECT_TRUE(back.offer(val(12, 1, 3)));
  // The same validations under validate_best = captures: episode 10 (9 captures).
  BestValidation by_captures;
  by_captures.set_captures_first(true);
  for (const ValidationResult& r : seq) by_captures.offer(r);
  EXPECT_EQ(by_captures.best().episode, 10);
}

}  // namespace
}  // namespace skyisle::rl
