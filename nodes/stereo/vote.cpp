// Temporal voting of door pairs over a sliding window (DRC stereo poster, section B: "repeat
// the steps ... over a sliding window of at least 10 frames to segment out significant door
// line pair(s)"). Each frame's doors are moved into the world frame with T_world_base, so a
// walking robot still accumulates votes on the same door. A door of the current frame is
// significant when doors matching it (centre within match_distance_m, width within
// match_width_m, normal within match_normal_deg, sign ignored) were seen in at least min_votes
// of the last `window` frames (this one included). Significant doors are output with their
// geometry averaged over the matches (one per frame, the nearest), moved back into the current
// base frame; score = votes / window. Doors stay index-aligned with their 2D candidates (the
// current frame's), and each gets a `door` box (the bounding box of its edges and top).
// Departure: the poster does not say how votes are matched or averaged; this is the simplest
// reading. A door the current frame missed is not output (no 2D edges to align it with).
// Inputs:  doors        Doors             this frame's doors (stereo.door_lines), base frame
//          candidates   DoorCandidates2D  their 2D edges, index-aligned
//          T_world_base Pose              odometry (optional; identity = robot standing still)
// Outputs: doors        Doors             significant doors, averaged, base frame
//          candidates   DoorCandidates2D  their 2D edges, index-aligned
//          boxes        Boxes             one `door` box per output door (pixels)
// Params:  window 10 frames, min_votes 5, match_distance_m 0.25, match_width_m 0.1,
//          match_normal_deg 30
// Example:
//   - id: vote
//     type: stereo.vote
//     params: {window: 10, min_votes: 5}
//     inputs: {doors: door_lines.doors, candidates: door_lines.candidates,
//              T_world_base: input.T_world_base}
#include <algorithm>
#include <cmath>
#include <deque>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"

namespace lintel::stereo {
namespace {

constexpr graph::Input<Doors> kDoorsIn{"doors", "this frame's doors, base frame"};
constexpr graph::Input<DoorCandidates2D> kCandidatesIn{"candidates",
                                                       "their 2D edges, index-aligned"};
constexpr graph::Input<Pose> kPose{"T_world_base", "odometry: base pose in the world"};
constexpr graph::Output<Doors> kDoorsOut{"doors", "significant doors, averaged, base frame"};
constexpr graph::Output<DoorCandidates2D> kCandidatesOut{"candidates",
                                                         "their 2D edges, index-aligned"};
constexpr graph::Output<Boxes> kBoxes{"boxes", "a door box per output door"};

constexpr const char* kExample = R"(- id: vote
  type: stereo.vote
  params: {window: 10, min_votes: 5}
  inputs: {doors: door_lines.doors, candidates: door_lines.candidates,
           T_world_base: input.T_world_base}
)";

Door transformed(const Door& door, const Eigen::Isometry3d& T) {
  Door out = door;
  out.center = T * door.center;
  out.normal = T.linear() * door.normal;
  for (auto& c : out.corners) c = T * c;
  if (out.handle) {
    out.handle->position = T * door.handle->position;
    out.handle->axis = T.linear() * door.handle->axis;
  }
  return out;
}

Box box_of(const DoorCandidate2D& candidate, double score) {
  std::vector<Eigen::Vector2d> ends{candidate.left.a, candidate.left.b, candidate.right.a,
                                    candidate.right.b};
  if (candidate.top) {
    ends.push_back(candidate.top->a);
    ends.push_back(candidate.top->b);
  }
  Box box;
  box.class_name = "door";
  box.x0 = box.x1 = ends[0].x();
  box.y0 = box.y1 = ends[0].y();
  for (const auto& e : ends) {
    box.x0 = std::min(box.x0, e.x());
    box.x1 = std::max(box.x1, e.x());
    box.y0 = std::min(box.y0, e.y());
    box.y1 = std::max(box.y1, e.y());
  }
  box.score = score;
  return box;
}

class Vote final : public graph::Node {
 public:
  explicit Vote(const graph::Params& p)
      : window_(static_cast<std::uint64_t>(p.get_int("window"))),
        min_votes_(static_cast<int>(p.get_int("min_votes"))),
        match_distance_m_(p.get_double("match_distance_m")),
        match_width_m_(p.get_double("match_width_m")),
        min_normal_cos_(
            std::cos(p.get_double("match_normal_deg") * 3.14159265358979323846 / 180.0)) {
    if (min_votes_ > static_cast<int>(window_))
      throw graph::NodeError("min_votes (" + std::to_string(min_votes_) +
                             ") cannot exceed the window (" + std::to_string(window_) + " frames)");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto doors = ctx.get(kDoorsIn);
    const auto candidates = ctx.get(kCandidatesIn);
    if (doors->size() != candidates->size())
      throw graph::NodeError("doors (" + std::to_string(doors->size()) + ") and candidates (" +
                             std::to_string(candidates->size()) +
                             ") are not index-aligned; feed both from the same stereo.door_lines");
    const auto pose = ctx.get(kPose);
    const Eigen::Isometry3d T_world_base = pose ? pose->T : Eigen::Isometry3d::Identity();
    const std::uint64_t seq = ctx.frame().seq;

    Frame current{seq, {}};
    for (const Door& d : *doors) current.doors.push_back(transformed(d, T_world_base));
    while (!history_.empty() && history_.front().seq + window_ <= seq) history_.pop_front();
    history_.push_back(current);

    Doors out_doors;
    DoorCandidates2D out_candidates;
    Boxes boxes;
    const Eigen::Isometry3d T_base_world = T_world_base.inverse();
    for (std::size_t i = 0; i < current.doors.size(); ++i) {
      const Door& door = current.doors[i];
      std::vector<const Door*> matches;
      for (const Frame& frame : history_)
        if (const Door* m = best_match(door, frame.doors)) matches.push_back(m);
      if (static_cast<int>(matches.size()) < min_votes_) continue;
      Door averaged = average(door, matches);
      averaged.score = static_cast<double>(matches.size()) / static_cast<double>(window_);
      out_doors.push_back(transformed(averaged, T_base_world));
      DoorCandidate2D candidate = (*candidates)[i];
      candidate.score = averaged.score;
      boxes.push_back(box_of(candidate, averaged.score));
      out_candidates.push_back(std::move(candidate));
    }
    ctx.emplace(kDoorsOut, std::move(out_doors));
    ctx.emplace(kCandidatesOut, std::move(out_candidates));
    ctx.emplace(kBoxes, std::move(boxes));
  }

 private:
  struct Frame {
    std::uint64_t seq;
    Doors doors;  // world frame
  };

  const Door* best_match(const Door& door, const Doors& others) const {
    const Door* best = nullptr;
    double best_distance = match_distance_m_;
    for (const Door& other : others) {
      const double distance = (other.center - door.center).norm();
      if (distance > best_distance || std::abs(other.width - door.width) > match_width_m_ ||
          std::abs(other.normal.dot(door.normal)) < min_normal_cos_)
        continue;
      best = &other;
      best_distance = distance;
    }
    return best;
  }

  static Door average(const Door& reference, const std::vector<const Door*>& matches) {
    Door out = reference;
    out.center.setZero();
    out.normal.setZero();
    out.width = out.height = 0;
    const bool corners = std::all_of(matches.begin(), matches.end(),
                                     [](const Door* d) { return d->corners.size() == 4; });
    if (corners) out.corners.assign(4, Eigen::Vector3d::Zero());
    const double w = 1.0 / static_cast<double>(matches.size());
    for (const Door* d : matches) {
      out.center += w * d->center;
      out.normal += (d->normal.dot(reference.normal) < 0 ? -w : w) * d->normal;
      out.width += w * d->width;
      out.height += w * d->height;
      if (corners)
        for (int c = 0; c < 4; ++c) out.corners[c] += w * d->corners[c];
    }
    out.normal.normalize();
    return out;
  }

  std::uint64_t window_;
  int min_votes_;
  double match_distance_m_, match_width_m_, min_normal_cos_;
  std::deque<Frame> history_;
};

}  // namespace

graph::NodeSpec vote_spec() {
  return graph::SpecBuilder(
             "stereo.vote",
             "Keeps door pairs seen in enough frames of a sliding window (world frame).")
      .input(kDoorsIn)
      .input(kCandidatesIn)
      .input(kPose, /*optional=*/true)
      .output(kDoorsOut)
      .output(kCandidatesOut)
      .output(kBoxes)
      .param_int("window", 10, "frames", 1, 1000,
                 "sliding window length (poster: at least 10 frames)")
      .param_int("min_votes", 5, "frames", 1, 1000,
                 "frames of the window in which a door must be seen to be output")
      .param_double("match_distance_m", 0.25, "m", 0, 10, "vote match: largest centre distance")
      .param_double("match_width_m", 0.1, "m", 0, 5, "vote match: largest width difference")
      .param_double("match_normal_deg", 30, "deg", 0, 90, "vote match: largest normal angle")
      .serial()
      .example(kExample)
      .make<Vote>();
}

}  // namespace lintel::stereo
