// Door candidates from vertical planes (Rusu et al. 2009, section IV / Algorithm 1 lines
// 5-10): a robust plane per cluster, the inliers bounded in the plane's 2D coordinates,
// two vertical door edges, the attributes A and the ADA / robot tests F(c_i, A, b_ADA, b_r).
//
// Departure (the paper's own failure case, Table I c/d): one plane with a 4 cm threshold
// swallows a leaf that sits a few centimetres behind or in front of its wall. Here each
// plane is decomposed further on a grid of cells (cell_m) in its (u, z) coordinates, from
// the full-resolution points within band_m of it: every cell keeps its mean plane offset
// and mean reflectivity (intensity / cos(incidence)); cells are grown into regions of equal
// offset (within offset_step_m, i.e. parallel planes a few cm apart) and equal reflectivity
// (within reflectivity_step, the intensity step between leaf and wall); empty or different
// cells between regions are the casing and gap edges. A region is a door candidate when it
// passes the ADA tests and differs from the plane's dominant region (the wall), or when it
// is the dominant region of a door-sized plane (an ajar or open leaf). A plane's grid is
// bounded by its full-resolution points, not by its P_Z inliers (one max_width_m beyond
// them), and a door's top edge is the highest row spanning a quarter of the median row
// width (docs/laser.md, steps 5 and 7). PCL-free header.
#pragma once

#include <string>
#include <vector>

#include "nodes/common/results.hpp"
#include "nodes/laser/scan.hpp"
#include "nodes/laser/surface.hpp"

namespace lintel::laser {

struct DoorParams {
  SurfaceParams surface;
  double cluster_tolerance_m = 0.06;
  int min_cluster_points = 60;
  double plane_threshold_m = 0.02;  // RMSAC inlier distance (paper: 4 cm)
  int max_planes_per_cluster = 3;
  int min_plane_points = 60;
  int sparse_retries = 3;  // doublings of leaf_m when a sparse sweep gives no normals
  double band_m = 0.05;    // full-resolution points within this of a plane
  double cell_m = 0.04;
  int min_cell_points = 2;
  double max_gap_m = 0.2;           // regions grow across empty rows up to this (one column)
  double offset_step_m = 0.012;     // cells further from a region's mean offset start another
  double reflectivity_step = 0.03;  // relative reflectivity step that starts another region
  double min_grazing_cos = 0.4;     // planes seen more obliquely (median cos) are "grazing"
  double min_height_m = 1.5;        // h_min (robot height)
  double min_edge_height_m = 1.2;   // each vertical edge at least this long
  double min_width_m = 0.75;        // ADA clear width 0.81 m less one cell of quantisation
  double max_width_m = 1.4;         // the paper's heuristic maximum
  double max_bottom_m = 0.2;        // a leaf reaches down to the floor (z = 0) within this
  double min_fill = 0.5;            // region cells / cells of its rectangle's occupied rows
  double closed_max_deg = 5;        // leaf within this of its wall: closed
  double open_min_deg = 45;         // more than this: open (else ajar)
  double wall_search_m = 1.5;       // a leaf's wall lies within this of the leaf centre
};

struct DoorCandidate {
  Door door;
  int plane = -1;            // index into the planes it came from
  bool whole_plane = false;  // the dominant region of a door-sized plane (a leaf of its own)
  double u_min = 0, u_max = 0, z_min = 0, z_max = 0;  // attributes A, plane coordinates
  double area = 0;                                    // m^2 of occupied cells
  int inliers = 0;                                    // full-resolution points in the region
  double left_edge_height = 0, right_edge_height = 0;
  double offset_m = 0;      // region offset from its plane (leaf behind wall: < 0)
  double reflectivity = 0;  // mean intensity / cos(incidence); 0 without intensity
};

// Robust vertical planes of one cluster, up to max_planes_per_cluster: RMSAC with the
// plane constrained parallel to Z (pcl SACMODEL_PARALLEL_PLANE), refitted by least squares,
// repeated on the outliers. Normals point towards `viewpoint`.
std::vector<VerticalPlane> fit_vertical_planes(const std::vector<Eigen::Vector3f>& points,
                                               const std::vector<int>& cluster,
                                               const Eigen::Vector3f& viewpoint,
                                               const DoorParams& params);

struct GridCell {
  int count = 0;
  double offset = 0;        // mean
  double reflectivity = 0;  // mean
};
struct PlaneGrid {
  double u0 = 0, z0 = 0, cell_m = 0.04;
  int nu = 0, nz = 0;
  std::vector<GridCell> cells;  // row-major, index iz * nu + iu
  const GridCell& at(int iu, int iz) const { return cells[static_cast<std::size_t>(iz * nu + iu)]; }
};

// Cells over [u_lo, u_hi] x [0, z_hi] of the full-resolution points within band_m of plane.
PlaneGrid build_plane_grid(const Scan& scan, const VerticalPlane& plane, double u_lo, double u_hi,
                           double z_hi, const DoorParams& params);

struct GridRegion {
  std::vector<int> cells;  // indices into PlaneGrid::cells
  int points = 0;
  double offset = 0, reflectivity = 0;
};
// Region growing over occupied cells (4-neighbours) by offset and reflectivity steps;
// regions sorted by point count, largest (the dominant one) first.
std::vector<GridRegion> segment_plane_grid(const PlaneGrid& grid, bool use_reflectivity,
                                           const DoorParams& params);

// The door candidates among the regions of one plane (ADA tests applied).
std::vector<DoorCandidate> plane_door_candidates(const PlaneGrid& grid,
                                                 const std::vector<GridRegion>& regions,
                                                 const VerticalPlane& plane, int plane_index,
                                                 bool use_reflectivity, const DoorParams& params);

// Whole chain on given clusters of P_Z (planes fitted in parallel with TBB): candidates
// after duplicate suppression, with state and opening angle, ranked by fitness.
std::vector<DoorCandidate> doors_from_clusters(const Scan& scan, const SurfacePoints& surface,
                                               const std::vector<std::vector<int>>& clusters,
                                               const DoorParams& params);

// The full door detector: vertical_surface_points -> euclidean_clusters -> doors_from_clusters.
std::vector<DoorCandidate> detect_doors(const Scan& scan, const DoorParams& params);

}  // namespace lintel::laser
