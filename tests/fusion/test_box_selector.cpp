// The box selector (nodes/fusion/box_selector.hpp; Kalman thesis Algorithm 1 and 3.7.2) on
// handcrafted candidate lists: each strategy, handle boxes never taken as doors, the handle box
// inside the selected door, and the initial target from a region of interest.
#include <gtest/gtest.h>

#include "nodes/fusion/box_selector.hpp"

namespace lintel::fusion {
namespace {

Box box(const std::string& cls, double x0, double y0, double x1, double y1, double score) {
  Box b;
  b.class_name = cls;
  b.x0 = x0;
  b.y0 = y0;
  b.x1 = x1;
  b.y1 = y1;
  b.score = score;
  return b;
}

const Box kValidation = box("validation", 100, 50, 300, 450, 1.0);
// The target (IoU ~0.83 with the validation box), a more confident door elsewhere, a handle
// box covering the validation box (must never be selected as a door), a handle inside the target.
const Boxes kCandidates{box("door", 400, 60, 600, 450, 0.95), box("handle", 100, 50, 300, 450, 0.5),
                        box("door", 110, 60, 300, 440, 0.80),
                        box("handle", 260, 240, 290, 260, 0.7),
                        box("handle", 450, 240, 480, 260, 0.9)};

TEST(BoxSelector, ConservativeTakesTheDetectionMatchingTheValidationBox) {
  const Selection s = select_box(kCandidates, kValidation, Strategy::Conservative);
  ASSERT_TRUE(s.door);
  EXPECT_DOUBLE_EQ(s.door->x0, 110);
  EXPECT_EQ(s.door->class_name, "door");
  EXPECT_FALSE(s.from_validation);
  ASSERT_TRUE(s.iou);
  EXPECT_NEAR(*s.iou, iou(kCandidates[2], kValidation), 1e-12);
  ASSERT_TRUE(s.handle);  // the handle inside the target, not the better-scoring one elsewhere
  EXPECT_DOUBLE_EQ(s.handle->x0, 260);
}

TEST(BoxSelector, ConservativeSkipsTheFrameWhenNothingMatches) {
  const Boxes others{box("door", 400, 60, 600, 450, 0.95), box("door", 150, 200, 300, 450, 0.9)};
  // The second door overlaps the validation box, but IoU 0.47 < 0.5.
  ASSERT_LT(iou(others[1], kValidation), 0.5);
  EXPECT_FALSE(select_box(others, kValidation, Strategy::Conservative).door);
  EXPECT_FALSE(select_box({}, kValidation, Strategy::Conservative).door);
  // A lower threshold accepts it.
  EXPECT_TRUE(select_box(others, kValidation, Strategy::Conservative, 0.4).door);
}

TEST(BoxSelector, BoldTakesTheValidationBoxWhenThereAreDetectionsButNoMatch) {
  const Boxes others{box("door", 400, 60, 600, 450, 0.95)};
  const Selection s = select_box(others, kValidation, Strategy::Bold);
  ASSERT_TRUE(s.door);
  EXPECT_TRUE(s.from_validation);
  EXPECT_EQ(s.door->class_name, "door");
  EXPECT_DOUBLE_EQ(s.door->x0, kValidation.x0);
  EXPECT_FALSE(s.iou);
  // No detections at all: bold skips; only handles: still no door detection, skip.
  EXPECT_FALSE(select_box({}, kValidation, Strategy::Bold).door);
  EXPECT_FALSE(
      select_box({box("handle", 260, 240, 290, 260, 0.7)}, kValidation, Strategy::Bold).door);
  // A match is still preferred to the validation box.
  EXPECT_FALSE(select_box(kCandidates, kValidation, Strategy::Bold).from_validation);
}

TEST(BoxSelector, AggressiveTakesTheValidationBoxEvenWithoutDetections) {
  const Selection s = select_box({}, kValidation, Strategy::Aggressive);
  ASSERT_TRUE(s.door);
  EXPECT_TRUE(s.from_validation);
  // With no validation box (target out of view) there is nothing to take.
  EXPECT_FALSE(select_box({}, std::nullopt, Strategy::Aggressive).door);
  EXPECT_FALSE(select_box(kCandidates, std::nullopt, Strategy::Conservative).door);
}

TEST(BoxSelector, DummyTakesTheMostConfidentDoorWhateverTheValidation) {
  const Selection s = select_box(kCandidates, kValidation, Strategy::Dummy);
  ASSERT_TRUE(s.door);
  EXPECT_DOUBLE_EQ(s.door->x0, 400);  // score 0.95: the wrong door, as the thesis warns
  ASSERT_TRUE(s.handle);
  EXPECT_DOUBLE_EQ(s.handle->x0, 450);
  EXPECT_TRUE(select_box(kCandidates, std::nullopt, Strategy::Dummy).door);
  EXPECT_FALSE(select_box({box("handle", 1, 1, 5, 5, 1)}, std::nullopt, Strategy::Dummy).door);
}

TEST(BoxSelector, StrategyNamesRoundTrip) {
  for (Strategy s : {Strategy::Conservative, Strategy::Bold, Strategy::Aggressive, Strategy::Dummy})
    EXPECT_EQ(strategy_from_name(name_of(s)), s);
  EXPECT_THROW(strategy_from_name("reckless"), std::invalid_argument);
}

TEST(InitialTarget, RegionOfInterestPicksTheDoorHoldingIt) {
  // A 2 x 2 px click inside the less confident door (thesis Fig. 3.1).
  const auto chosen = select_initial(kCandidates, box("roi", 200, 200, 202, 202, 0));
  ASSERT_TRUE(chosen);
  EXPECT_DOUBLE_EQ(chosen->x0, 110);
  // A region in no door: no target yet.
  EXPECT_FALSE(select_initial(kCandidates, box("roi", 5, 5, 20, 20, 0)));
  // Without a region: the best-scoring door (never a handle).
  const auto best = select_initial(kCandidates, std::nullopt);
  ASSERT_TRUE(best);
  EXPECT_DOUBLE_EQ(best->x0, 400);
  // Equal scores: the larger box.
  const auto larger =
      select_initial({box("door", 0, 0, 10, 10, 1), box("door", 0, 0, 50, 50, 1)}, std::nullopt);
  ASSERT_TRUE(larger);
  EXPECT_DOUBLE_EQ(larger->x1, 50);
  // Equal scores and an image centre: the box nearest it (the robot faces its target).
  const auto centred =
      select_initial({box("door", 0, 0, 100, 300, 1), box("door", 280, 100, 360, 380, 1)},
                     std::nullopt, "door", std::make_pair(319.5, 239.5));
  ASSERT_TRUE(centred);
  EXPECT_DOUBLE_EQ(centred->x0, 280);
}

}  // namespace
}  // namespace lintel::fusion
