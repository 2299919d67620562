// Door candidates from a tilting-laser scan (Rusu et al. 2009, section IV, Algorithm 1):
// voxel pass, normals from the full-resolution neighbourhood oriented towards the viewpoint
// (eq. 1), points with normals perpendicular to Z, Euclidean clusters, a robust vertical plane
// per cluster (TBB over clusters), inliers bounded in the plane, two vertical edges, the
// attributes and the ADA / robot tests, a fitness score, candidates ranked best first.
// Departures: each plane is decomposed into regions of equal offset and reflectivity so that
// a leaf a few cm behind, in front of or flush with its wall in a casing is separated from it
// (the paper's Table I c/d failure), planes are refitted on the outliers so a leaf ajar by
// 10-30 deg gets its own plane, a region that matches its wall is no door (Table I a), planes
// seen at grazing incidence and sparse sweeps are handled (min_grazing_cos, sparse_retries),
// and no prior door is needed. Steps: nodes/laser/surface.hpp, nodes/laser/door_candidates.hpp.
// state/angle_deg: closed (angle 0) for a leaf inside its wall's plane; for a leaf on its own
// plane the angle to the largest plane within wall_search_m (closed < closed_max_deg <= ajar
// <= open_min_deg < open); with no wall in view the state stays closed, angle 0.
// Inputs:  cloud      Cloud  base frame (z up, floor z = 0), full resolution; XYZI for intensity
//          viewpoint  Pose   optional: T_base_sensor, its translation is v of eq. (1)
// Outputs: doors      Doors  ranked by score (center, normal, width, height, corners, state, angle)
// Params:  leaf_m 0.03, vertical_tolerance_deg 20, cluster_tolerance_m 0.06, plane_threshold_m
//          0.02, cell_m 0.04, offset_step_m 0.012, reflectivity_step 0.03, min_height_m 1.5,
//          min_width_m 0.75, max_width_m 1.4, ... (see the spec below)
// Example:
//   - id: doors
//     type: laser.doors
//     params: {min_height_m: 1.5, min_width_m: 0.75, max_width_m: 1.4}
//     inputs: {cloud: crop.cloud, viewpoint: input.T_base_sensor}
#include "graph/node.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/laser/door_candidates.hpp"

namespace lintel::laser {
namespace {

constexpr graph::Input<AnyCloud> kCloud{"cloud", "scan in the base frame (XYZI keeps intensity)"};
constexpr graph::Input<Pose> kViewpoint{"viewpoint", "T_base_sensor; its origin is the viewpoint"};
constexpr graph::Output<Doors> kDoors{"doors", "door candidates, best first"};

constexpr const char* kExample = R"(- id: doors
  type: laser.doors
  params: {min_height_m: 1.5, min_width_m: 0.75, max_width_m: 1.4}
  inputs: {cloud: crop.cloud, viewpoint: input.T_base_sensor}
)";

class LaserDoors final : public graph::Node {
 public:
  explicit LaserDoors(const graph::Params& p) {
    params_.surface.leaf_m = p.get_double("leaf_m");
    params_.surface.vertical_tolerance_deg = p.get_double("vertical_tolerance_deg");
    params_.cluster_tolerance_m = p.get_double("cluster_tolerance_m");
    params_.min_cluster_points = static_cast<int>(p.get_int("min_cluster_points"));
    params_.plane_threshold_m = p.get_double("plane_threshold_m");
    params_.max_planes_per_cluster = static_cast<int>(p.get_int("max_planes_per_cluster"));
    params_.band_m = p.get_double("band_m");
    params_.cell_m = p.get_double("cell_m");
    params_.offset_step_m = p.get_double("offset_step_m");
    params_.reflectivity_step = p.get_double("reflectivity_step");
    params_.min_height_m = p.get_double("min_height_m");
    params_.min_edge_height_m = p.get_double("min_edge_height_m");
    params_.min_width_m = p.get_double("min_width_m");
    params_.max_width_m = p.get_double("max_width_m");
    params_.max_bottom_m = p.get_double("max_bottom_m");
    params_.min_fill = p.get_double("min_fill");
    params_.min_cell_points = static_cast<int>(p.get_int("min_cell_points"));
    params_.max_gap_m = p.get_double("max_gap_m");
    params_.min_grazing_cos = p.get_double("min_grazing_cos");
    params_.sparse_retries = static_cast<int>(p.get_int("sparse_retries"));
    params_.closed_max_deg = p.get_double("closed_max_deg");
    params_.open_min_deg = p.get_double("open_min_deg");
    const auto v = p.get_list("viewpoint");
    viewpoint_ = Eigen::Vector3f(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                 static_cast<float>(v[2]));
    if (params_.min_width_m >= params_.max_width_m)
      throw graph::NodeError("min_width_m must be smaller than max_width_m; lower min_width_m");
  }

  void process(graph::ProcessContext& ctx) override {
    Eigen::Vector3f viewpoint = viewpoint_;
    if (const auto pose = ctx.get(kViewpoint)) viewpoint = pose->T.translation().cast<float>();
    const graph::Packet* packet = ctx.packet(kCloud.name);
    if (packet == nullptr) throw graph::NodeError("input 'cloud' is missing; connect a cloud");
    const Scan scan = scan_from_packet(*packet, viewpoint);
    Doors doors;
    for (auto& candidate : detect_doors(scan, params_)) doors.push_back(std::move(candidate.door));
    ctx.emplace(kDoors, std::move(doors));
  }

 private:
  DoorParams params_;
  Eigen::Vector3f viewpoint_;
};

}  // namespace

graph::NodeSpec doors_spec() {
  const DoorParams d;
  return graph::SpecBuilder("laser.doors",
                            "Door candidates in a laser scan (Rusu et al. 2009, IV).")
      .input(kCloud)
      .input(kViewpoint, /*optional=*/true)
      .output(kDoors)
      .param_list("viewpoint", std::vector<double>{0, 0, 0}, 3, "m",
                  "viewpoint v of eq. (1) in the base frame when no viewpoint input is connected")
      .param_double("leaf_m", d.surface.leaf_m, "m", 0.005, 0.5,
                    "voxel edge of the downsampled P_d")
      .param_double("vertical_tolerance_deg", d.surface.vertical_tolerance_deg, "deg", 1, 60,
                    "normals within this of horizontal are kept (n . Z ~ 0)")
      .param_double("cluster_tolerance_m", d.cluster_tolerance_m, "m", 0.01, 1,
                    "Euclidean clustering distance")
      .param_int("min_cluster_points", d.min_cluster_points, "voxels", 3, 1e7,
                 "smaller clusters are dropped")
      .param_double("plane_threshold_m", d.plane_threshold_m, "m", 0.002, 0.2,
                    "RMSAC inlier distance (paper: 4 cm; 2 cm separates a leaf 3 cm off its wall)")
      .param_int("max_planes_per_cluster", d.max_planes_per_cluster, "planes", 1, 20,
                 "planes fitted per cluster, each on the previous outliers")
      .param_double("band_m", d.band_m, "m", 0.005, 0.5,
                    "full-resolution points within this of a plane enter its cell grid")
      .param_double("cell_m", d.cell_m, "m", 0.01, 0.5, "cell size of the plane decomposition")
      .param_double("offset_step_m", d.offset_step_m, "m", 0.001, 0.2,
                    "a cell this far from a region's mean plane offset starts another region")
      .param_double("reflectivity_step", d.reflectivity_step, "ratio", 0.001, 1,
                    "relative reflectivity (intensity / cos incidence) step between regions")
      .param_double("min_height_m", d.min_height_m, "m", 0.5, 5, "h_min: minimum door height")
      .param_double("min_edge_height_m", d.min_edge_height_m, "m", 0.1, 5,
                    "minimum length of each vertical door edge")
      .param_double("min_width_m", d.min_width_m, "m", 0.3, 3,
                    "minimum width (ADA 0.81 m clear width less quantisation)")
      .param_double("max_width_m", d.max_width_m, "m", 0.3, 5, "maximum width (paper: 1.4 m)")
      .param_double("max_bottom_m", d.max_bottom_m, "m", 0, 1,
                    "the leaf must reach down to within this of the floor")
      .param_double("min_fill", d.min_fill, "ratio", 0, 1,
                    "occupied cells / cells of the door rectangle's occupied rows")
      .param_int("min_cell_points", d.min_cell_points, "points", 1, 10000,
                 "cells with fewer full-resolution points are empty")
      .param_double("max_gap_m", d.max_gap_m, "m", 0, 1,
                    "regions grow across empty rows up to this (sparse tilt steps)")
      .param_double("min_grazing_cos", d.min_grazing_cos, "cos", 0, 1,
                    "planes seen more obliquely get a wider grid, 1-point cells, no reflectivity")
      .param_int("sparse_retries", d.sparse_retries, "doublings", 0, 5,
                 "times leaf_m is doubled while a sparse sweep gives no vertical surface")
      .param_double("closed_max_deg", d.closed_max_deg, "deg", 0, 90,
                    "leaf-to-wall angle below which a door is closed")
      .param_double("open_min_deg", d.open_min_deg, "deg", 0, 90,
                    "leaf-to-wall angle above which a door is open (else ajar)")
      .example(kExample)
      .make<LaserDoors>();
}

}  // namespace lintel::laser
