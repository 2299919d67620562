// stereo.vote: a door seen in enough frames of the window is kept (in the world frame, while
// the robot moves) with averaged geometry; a one-frame ghost is dropped; doors, candidates and
// boxes stay index-aligned.
#include <gtest/gtest.h>

#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "stereo_scenes.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::stereo {
namespace {

using graph::NodeHarness;
using lintel::testing::node_registry;
using testing::share;

Door door_at(const Eigen::Vector3d& center, double width) {
  Door d;
  d.center = center;
  d.normal = -Eigen::Vector3d::UnitX();
  d.width = width;
  d.height = 2.05;
  d.corners = {center, center, center, center};
  return d;
}

DoorCandidate2D candidate(double u) {
  DoorCandidate2D c;
  c.left = {{u, 100}, {u, 400}};
  c.right = {{u + 200, 110}, {u + 200, 390}};
  return c;
}

TEST(StereoVote, KeepsADoorSeenInEnoughFramesWhileTheRobotMovesAndDropsAGhost) {
  NodeHarness vote(node_registry(), "stereo.vote", "{window: 10, min_votes: 4}");
  const Eigen::Vector3d door_world(3.0, 0.1, 1.0);
  for (int frame = 0; frame < 12; ++frame) {
    // The robot walks towards the door at 0.1 m per frame; the door stays put in the world.
    Pose pose;
    pose.T.translation() = Eigen::Vector3d(0.1 * frame, 0, 0);
    const Eigen::Vector3d noise(0.01 * ((frame % 3) - 1), 0, 0);
    Doors doors{door_at(pose.T.inverse() * door_world + noise, 0.9 + 0.01 * (frame % 2))};
    DoorCandidates2D candidates{candidate(100)};
    if (frame == 5) {  // a ghost seen once
      doors.push_back(door_at(pose.T.inverse() * Eigen::Vector3d(3.0, -1.5, 1.0), 0.95));
      candidates.push_back(candidate(450));
    }
    vote.feed("doors", share(doors))
        .feed("candidates", share(candidates))
        .feed("T_world_base", share(pose));
    graph::FrameInfo info;
    info.seq = static_cast<std::uint64_t>(frame);
    info.frame = frame;
    vote.run(info);
    const auto out = vote.output<Doors>("doors");
    const auto out_candidates = vote.output<DoorCandidates2D>("candidates");
    const auto boxes = vote.output<Boxes>("boxes");
    ASSERT_EQ(out->size(), out_candidates->size());
    ASSERT_EQ(out->size(), boxes->size());
    if (frame < 3) {
      EXPECT_TRUE(out->empty()) << "frame " << frame;
      continue;
    }
    ASSERT_EQ(out->size(), 1u) << "frame " << frame;  // never the ghost
    const Door& d = out->front();
    // Averaged and back in the current base frame.
    EXPECT_NEAR((pose.T * d.center - door_world).norm(), 0.0, 0.01) << "frame " << frame;
    EXPECT_NEAR(d.width, 0.905, 0.006);
    EXPECT_NEAR(d.score, std::min(frame + 1, 10) / 10.0, 1e-9);
    EXPECT_EQ(out_candidates->front().left.a.x(), 100);
    EXPECT_EQ(boxes->front().class_name, "door");
    EXPECT_DOUBLE_EQ(boxes->front().x0, 100);
    EXPECT_DOUBLE_EQ(boxes->front().x1, 300);
    EXPECT_DOUBLE_EQ(boxes->front().y0, 100);
    EXPECT_DOUBLE_EQ(boxes->front().y1, 400);
  }
}

TEST(StereoVote, ForgetsFramesThatLeftTheWindow) {
  NodeHarness vote(node_registry(), "stereo.vote", "{window: 10, min_votes: 3}");
  for (int frame = 0; frame < 14; ++frame) {
    // Seen in frames 0-2 only, then at frame 13 again: frames 0-2 are out of the window.
    Doors doors;
    DoorCandidates2D candidates;
    if (frame <= 2 || frame == 13) {
      doors.push_back(door_at({2, 0, 1}, 0.9));
      candidates.push_back(candidate(100));
    }
    vote.feed("doors", share(doors)).feed("candidates", share(candidates));
    graph::FrameInfo info;
    info.seq = static_cast<std::uint64_t>(frame);
    vote.run(info);
    const auto out = vote.output<Doors>("doors");
    EXPECT_EQ(out->size(), frame == 2 ? 1u : 0u) << "frame " << frame;
  }
}

TEST(StereoVote, RefusesMisalignedInputAndImpossibleVotes) {
  EXPECT_THROW(NodeHarness(node_registry(), "stereo.vote", "{window: 10, min_votes: 11}"),
               graph::NodeError);
  NodeHarness vote(node_registry(), "stereo.vote");
  vote.feed("doors", share(Doors{door_at({2, 0, 1}, 0.9)}))
      .feed("candidates", share(DoorCandidates2D{}));
  EXPECT_THROW(vote.run(), graph::NodeError);
}

}  // namespace
}  // namespace lintel::stereo
