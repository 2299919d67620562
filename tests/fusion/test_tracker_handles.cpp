// fusion.door_tracker with handles from the handle heat-map network (handle_source; docs/fusion.md,
// "Handles from the heat-map network"), on the fixtures' ray-cast door (rgbd_fixtures.hpp) seen
// from a camera approaching from 3.2 m to 1.9 m:
// - a handle box on the bare leaf (the box-based handle falls onto the plane, far from the
//   lever) against a network handle at the lever: network and auto follow the network, boxes
//   the box, and the best-scoring handle that is on the door is the one taken;
// - network handles off the door (beside the leaf, too far in front) are refused, and auto then
//   tracks exactly what boxes does;
// - without handles (or with handle_source boxes) the filter is bit-identical to today's;
// - the node refuses handle_source network with nothing on `handles`.
#include <gtest/gtest.h>

#include "graph/testing.hpp"
#include "nodes/common/types.hpp"
#include "nodes/fusion/door_tracker_core.hpp"
#include "nodes/fusion/kalman.hpp"
#include "tests/fusion/rgbd_fixtures.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::fusion {
namespace {

// The fixtures' wall frame (x right, y up, z out of the wall) as a lintel base frame (x forward
// into the wall, y left, z up), as in test_door_tracker.cpp.
Eigen::Isometry3d T_base_wall() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, 1);
  T.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
  return T;
}

struct Frame {
  Depth depth;
  Camera camera;
  Boxes boxes;
  Eigen::Vector3d handle_base;   // the lever plate's centre, base frame (= world: no odometry)
  Eigen::Vector3d lateral_base;  // unit, along the leaf's width, base frame
  Eigen::Vector3d normal_base;   // unit, the leaf's normal towards the camera, base frame
};

// Frame k of the approach. `handle_box_shift_px` moves the handle box sideways in the image
// (negative: towards the hinge), e.g. onto the bare leaf.
Frame approach(int k, double handle_box_shift_px = 0) {
  lintel::testing::DoorScene scene;
  scene.distance = 3.2 - 0.12 * k;  // the whole leaf stays in view
  scene.seed = static_cast<std::uint32_t>(k + 1);
  const lintel::testing::RenderedDoor truth = lintel::testing::render_door(scene);
  Frame f;
  f.depth = truth.depth;
  f.camera = truth.camera;
  f.camera.T_base_camera = T_base_wall() * truth.T_wall_camera;
  Box door = truth.door_box;
  door.class_name = "door";
  door.score = 0.9;
  f.boxes.push_back(door);
  if (truth.handle_visible) {
    Box handle = truth.handle_box;
    handle.class_name = "handle";
    handle.score = 0.8;
    handle.x0 += handle_box_shift_px;
    handle.x1 += handle_box_shift_px;
    f.boxes.push_back(handle);
  }
  f.handle_base = f.camera.T_base_camera * truth.handle;
  f.normal_base = f.camera.T_base_camera.linear() * truth.normal;
  f.lateral_base = f.camera.T_base_camera.linear() * (truth.corners[1] - truth.corners[0]);
  f.lateral_base.normalize();
  return f;
}

Handle network_handle(const Eigen::Vector3d& position, double score) {
  Handle h;
  h.position = position;
  h.score = score;
  h.cue = "heatmap";
  return h;
}

TrackerParams with_source(HandleSource source) {
  TrackerParams p;
  p.handle_source = source;
  return p;
}

constexpr int kFrames = 10;
constexpr double kHandleBoxShiftPx = -80;  // the leaf is 130-215 px wide: the box on bare leaf

TEST(DoorTrackerHandles, FollowsTheNetworkHandleWhenTheBoxIsOff) {
  DoorTracker boxes{with_source(HandleSource::Boxes)};
  DoorTracker network{with_source(HandleSource::Network)};
  DoorTracker automatic{with_source(HandleSource::Auto)};
  Door last_boxes, last_network, last_auto;
  Frame f;
  for (int k = 0; k < kFrames; ++k) {
    f = approach(k, kHandleBoxShiftPx);
    // The network's handle: a few millimetres off the lever (per axis), the way its decoding
    // (peak + front depth) lands; and a better-scoring one on the wall beside the leaf, which
    // must lose to it.
    const Eigen::Vector3d small_error(0.004, -0.003, 0.002);
    const Handles handles{network_handle(f.handle_base + small_error, 0.7),
                          network_handle(f.handle_base + 0.6 * f.lateral_base, 0.95)};
    const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
    const TrackerFrame b = boxes.step(f.boxes, f.depth, f.camera, still, &handles);
    const TrackerFrame n = network.step(f.boxes, f.depth, f.camera, still, &handles);
    const TrackerFrame a = automatic.step(f.boxes, f.depth, f.camera, still, &handles);
    ASSERT_TRUE(b.door && n.door && a.door) << "frame " << k;
    EXPECT_TRUE(n.door->track->gated_blocks.empty()) << "frame " << k;
    last_boxes = *b.door;
    last_network = *n.door;
    last_auto = *a.door;
  }
  ASSERT_TRUE(last_boxes.handle && last_network.handle && last_auto.handle);
  // Every network measurement is the lever + the same 5.4 mm offset, so the filtered handle is
  // that point to well within 1 cm (the tolerance leaves room for the gate-free averaging only).
  EXPECT_LT((last_network.handle->position - f.handle_base).norm(), 0.01);
  EXPECT_LT((last_auto.handle->position - f.handle_base).norm(), 0.01);
  EXPECT_EQ(last_network.handle->cue, "heatmap");
  EXPECT_EQ(last_auto.handle->cue, "heatmap");
  // The shifted box's handle falls back onto the plane at the box centre's ray: 6 cm behind the
  // lever plate and 80 px (more than 25 cm at 1.9-3.2 m) across; boxes is at least 10 cm off.
  EXPECT_GT((last_boxes.handle->position - f.handle_base).norm(), 0.10);
  EXPECT_EQ(last_boxes.handle->cue, "geometry");
}

TEST(DoorTrackerHandles, RefusesNetworkHandlesOffTheDoorAndAutoFallsBackToTheBox) {
  DoorTracker boxes{with_source(HandleSource::Boxes)};
  DoorTracker automatic{with_source(HandleSource::Auto)};
  DoorTracker network{with_source(HandleSource::Network)};
  for (int k = 0; k < kFrames; ++k) {
    const Frame f = approach(k);
    // 0.5 m beside the leaf (the lever is 7 cm from the latch edge: 43 cm outside the leaf) and
    // 0.3 m in front of the lever (0.36 m off the plane, beyond 0.15 m).
    const Handles off{network_handle(f.handle_base + 0.5 * f.lateral_base, 0.9),
                      network_handle(f.handle_base + 0.3 * f.normal_base, 0.8)};
    const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
    const TrackerFrame b = boxes.step(f.boxes, f.depth, f.camera, still);
    const TrackerFrame a = automatic.step(f.boxes, f.depth, f.camera, still, &off);
    const TrackerFrame n = network.step(f.boxes, f.depth, f.camera, still, &off);
    ASSERT_TRUE(b.door && a.door && n.door) << "frame " << k;
    // auto took the box's handle: the same filter, to the bit.
    EXPECT_EQ(automatic.filter().x(), boxes.filter().x()) << "frame " << k;
    EXPECT_EQ(automatic.filter().P(), boxes.filter().P()) << "frame " << k;
    // network alone has no handle measurement at all.
    EXPECT_FALSE(n.door->handle) << "frame " << k;
  }
  EXPECT_TRUE(boxes.filter().handle_known());
}

TEST(DoorTrackerHandles, WithoutHandlesTheFilterIsUnchanged) {
  DoorTracker today{TrackerParams{}};
  DoorTracker automatic{with_source(HandleSource::Auto)};
  DoorTracker boxes_with_handles{with_source(HandleSource::Boxes)};
  for (int k = 0; k < kFrames; ++k) {
    const Frame f = approach(k, kHandleBoxShiftPx);
    const Handles handles{network_handle(f.handle_base, 0.9)};
    const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
    const TrackerFrame t = today.step(f.boxes, f.depth, f.camera, still);
    automatic.step(f.boxes, f.depth, f.camera, still, nullptr);
    // handle_source boxes ignores the handles.
    const TrackerFrame b = boxes_with_handles.step(f.boxes, f.depth, f.camera, still, &handles);
    EXPECT_EQ(automatic.filter().x(), today.filter().x()) << "frame " << k;
    EXPECT_EQ(automatic.filter().P(), today.filter().P()) << "frame " << k;
    EXPECT_EQ(boxes_with_handles.filter().x(), today.filter().x()) << "frame " << k;
    EXPECT_EQ(boxes_with_handles.filter().P(), today.filter().P()) << "frame " << k;
    ASSERT_TRUE(t.door && b.door);
    EXPECT_EQ(t.door->track->updated_blocks, b.door->track->updated_blocks);
  }
}

TEST(DoorTrackerHandlesNode, NetworkNeedsTheHandlesInput) {
  const Frame f = approach(0);
  graph::NodeHarness node(lintel::testing::node_registry(), "fusion.door_tracker",
                          "{handle_source: network}");
  node.feed("boxes", std::make_shared<const Boxes>(f.boxes));
  node.feed("depth", std::make_shared<const Depth>(f.depth));
  node.feed("camera", std::make_shared<const Camera>(f.camera));
  try {
    node.run();
    FAIL() << "handle_source network without handles must be refused";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("handles"), std::string::npos) << e.what();
  }
  node.feed("handles",
            std::make_shared<const Handles>(Handles{network_handle(f.handle_base, 0.9)}));
  node.run();
  const auto doors = node.output<Doors>("doors");
  ASSERT_EQ(doors->size(), 1u);
  ASSERT_TRUE((*doors)[0].handle);
  EXPECT_EQ((*doors)[0].handle->cue, "heatmap");
  EXPECT_THROW(graph::NodeHarness(lintel::testing::node_registry(), "fusion.door_tracker",
                                  "{network_handle_min_offset_m: 0.2}"),
               graph::NodeError);
}

}  // namespace
}  // namespace lintel::fusion
