// Plane decomposition into cells and regions, door edges, attributes and ADA tests, state
// and ranking (Rusu et al. 2009, section IV; the departures are listed in
// door_candidates.hpp). Edges: the paper fits "the two best vertical lines" to the 2D
// polygon; here each edge is the median over rows of the region's left (right) boundary,
// and its height is the length of the rows that agree with it within one cell.
#include "nodes/laser/door_candidates.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lintel::laser {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinRowWidthShare = 0.25;  // of the median row width: rows above are no leaf

double median_of(std::vector<int> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

bool similar(const GridCell& cell, double offset, double reflectivity, bool use_reflectivity,
             const DoorParams& params) {
  if (std::abs(cell.offset - offset) > params.offset_step_m) return false;
  if (!use_reflectivity || reflectivity <= 0) return true;
  return std::abs(cell.reflectivity / reflectivity - 1.0) <= params.reflectivity_step;
}

}  // namespace

PlaneGrid build_plane_grid(const Scan& scan, const VerticalPlane& plane, double u_lo, double u_hi,
                           double z_hi, const DoorParams& params) {
  PlaneGrid grid;
  grid.cell_m = params.cell_m;
  grid.u0 = u_lo;
  grid.z0 = 0;
  grid.nu = std::max(1, static_cast<int>(std::ceil((u_hi - u_lo) / params.cell_m)));
  grid.nz = std::max(1, static_cast<int>(std::ceil(z_hi / params.cell_m)));
  grid.cells.assign(static_cast<std::size_t>(grid.nu) * static_cast<std::size_t>(grid.nz), {});
  const Eigen::Vector3d u_axis = plane.u_axis();
  const Eigen::Vector3d viewpoint = scan.viewpoint.cast<double>();
  const double inverse_cell = 1.0 / params.cell_m;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3d p = scan.points[i].cast<double>();
    const double offset = plane.offset(p);
    if (std::abs(offset) > params.band_m) continue;
    const int iu = static_cast<int>(std::floor((u_axis.dot(p) - u_lo) * inverse_cell));
    const int iz = static_cast<int>(std::floor(p.z() * inverse_cell));
    if (iu < 0 || iu >= grid.nu || iz < 0 || iz >= grid.nz) continue;
    GridCell& cell = grid.cells[static_cast<std::size_t>(iz * grid.nu + iu)];
    double reflectivity = 0;
    if (scan.has_intensity()) {
      const Eigen::Vector3d ray = (viewpoint - p).normalized();
      reflectivity = scan.intensity[i] / std::max(0.2, std::abs(ray.dot(plane.normal)));
    }
    cell.count += 1;
    cell.offset += offset;
    cell.reflectivity += reflectivity;
  }
  for (GridCell& cell : grid.cells) {
    if (cell.count == 0) continue;
    cell.offset /= cell.count;
    cell.reflectivity /= cell.count;
  }
  return grid;
}

std::vector<GridRegion> segment_plane_grid(const PlaneGrid& grid, bool use_reflectivity,
                                           const DoorParams& params) {
  std::vector<GridRegion> regions;
  const int max_gap_rows = static_cast<int>(std::floor(params.max_gap_m / grid.cell_m + 1e-9));
  const int max_gap_columns = std::min(1, max_gap_rows);
  std::vector<int> label(grid.cells.size(), -1);
  std::vector<int> frontier;
  for (std::size_t seed = 0; seed < grid.cells.size(); ++seed) {
    if (label[seed] >= 0 || grid.cells[seed].count < params.min_cell_points) continue;
    GridRegion region;
    double offset_sum = 0, reflectivity_sum = 0;
    const auto join = [&](int index) {
      const GridCell& cell = grid.cells[static_cast<std::size_t>(index)];
      label[static_cast<std::size_t>(index)] = static_cast<int>(regions.size());
      region.cells.push_back(index);
      region.points += cell.count;
      offset_sum += cell.offset * cell.count;
      reflectivity_sum += cell.reflectivity * cell.count;
      region.offset = offset_sum / region.points;
      region.reflectivity = reflectivity_sum / region.points;
      frontier.push_back(index);
    };
    join(static_cast<int>(seed));
    while (!frontier.empty()) {
      const int index = frontier.back();
      frontier.pop_back();
      const int iu = index % grid.nu, iz = index / grid.nu;
      // 4-neighbours, looking across up to max_gap empty cells (sparse tilt steps, grazing
      // views): the nearest occupied cell in each direction.
      const int steps[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
      for (const auto& [du, dz] : steps) {
        const int max_gap = dz != 0 ? max_gap_rows : max_gap_columns;
        for (int k = 1; k <= max_gap + 1; ++k) {
          const int nu = iu + k * du, nz = iz + k * dz;
          if (nu < 0 || nu >= grid.nu || nz < 0 || nz >= grid.nz) break;
          const int next = nz * grid.nu + nu;
          const GridCell& cell = grid.cells[static_cast<std::size_t>(next)];
          if (cell.count == 0) continue;  // empty: look further
          if (label[static_cast<std::size_t>(next)] < 0 && cell.count >= params.min_cell_points &&
              similar(cell, region.offset, region.reflectivity, use_reflectivity, params))
            join(next);
          break;
        }
      }
    }
    regions.push_back(std::move(region));
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const GridRegion& a, const GridRegion& b) { return a.points > b.points; });
  return regions;
}

std::vector<DoorCandidate> plane_door_candidates(const PlaneGrid& grid,
                                                 const std::vector<GridRegion>& regions,
                                                 const VerticalPlane& plane, int plane_index,
                                                 bool use_reflectivity, const DoorParams& params) {
  std::vector<DoorCandidate> out;
  if (regions.empty()) return out;
  const GridRegion& dominant = regions.front();
  // A door has at least a leaf width of cells in some row (rows may be empty: sparse sweeps).
  const int min_cells = static_cast<int>(params.min_width_m / params.cell_m);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const GridRegion& region = regions[r];
    if (static_cast<int>(region.cells.size()) < min_cells) continue;
    if (r > 0) {  // must differ from the wall: another parallel plane or another material
      GridCell as_cell{1, region.offset, region.reflectivity};
      if (similar(as_cell, dominant.offset, dominant.reflectivity, use_reflectivity, params))
        continue;
    }
    int iz_min = grid.nz, iz_max = -1;
    for (const int c : region.cells) {
      iz_min = std::min(iz_min, c / grid.nu);
      iz_max = std::max(iz_max, c / grid.nu);
    }
    std::vector<int> left(static_cast<std::size_t>(iz_max - iz_min + 1), grid.nu);
    std::vector<int> right(left.size(), -1);
    for (const int c : region.cells) {
      const auto row = static_cast<std::size_t>(c / grid.nu - iz_min);
      left[row] = std::min(left[row], c % grid.nu);
      right[row] = std::max(right[row], c % grid.nu);
    }
    // Top edge: the highest row that still spans the leaf. Above an ajar leaf, the wall over
    // the opening crosses the leaf's plane along the hinge line, and the few cells of that
    // line within offset_step_m of the leaf join its region as a column one or two cells
    // wide up to the ceiling, which would raise the door's top and centre. Rows narrower
    // than a quarter of the region's median row width are not leaf (a leaf row spans the
    // leaf; a strip cut off by the tilt range at close range still spans half of it).
    std::vector<int> widths;
    for (std::size_t row = 0; row < left.size(); ++row)
      if (right[row] >= 0) widths.push_back(right[row] - left[row] + 1);
    const double min_row_width = kMinRowWidthShare * median_of(widths);
    const auto row_of = [&](int iz) { return static_cast<std::size_t>(iz - iz_min); };
    while (iz_max > iz_min && (right[row_of(iz_max)] < 0 ||
                               right[row_of(iz_max)] - left[row_of(iz_max)] + 1 < min_row_width))
      --iz_max;
    std::vector<int> lefts, rights;
    int cells_in_rows = 0;
    for (std::size_t row = 0; row <= row_of(iz_max); ++row) {
      if (right[row] < 0) continue;
      lefts.push_back(left[row]);
      rights.push_back(right[row]);
    }
    for (const int c : region.cells) cells_in_rows += c / grid.nu <= iz_max ? 1 : 0;
    const double left_edge = median_of(lefts), right_edge = median_of(rights);
    int left_rows = 0, right_rows = 0;
    for (std::size_t k = 0; k < lefts.size(); ++k) {
      left_rows += std::abs(lefts[k] - left_edge) <= 1 ? 1 : 0;
      right_rows += std::abs(rights[k] - right_edge) <= 1 ? 1 : 0;
    }
    DoorCandidate candidate;
    candidate.plane = plane_index;
    candidate.whole_plane = r == 0;
    candidate.u_min = grid.u0 + left_edge * grid.cell_m;
    candidate.u_max = grid.u0 + (right_edge + 1) * grid.cell_m;
    candidate.z_min = grid.z0 + iz_min * grid.cell_m;
    candidate.z_max = grid.z0 + (iz_max + 1) * grid.cell_m;
    if (candidate.z_min <= params.max_bottom_m) candidate.z_min = 0;  // leaf reaches the floor
    const double height_span = (iz_max + 1 - iz_min) * grid.cell_m;
    const double rows = static_cast<double>(lefts.size());  // occupied rows
    candidate.left_edge_height = left_rows / rows * height_span;
    candidate.right_edge_height = right_rows / rows * height_span;
    candidate.area = static_cast<double>(region.cells.size()) * grid.cell_m * grid.cell_m;
    candidate.inliers = region.points;
    candidate.offset_m = region.offset;
    candidate.reflectivity = region.reflectivity;
    const double width = candidate.u_max - candidate.u_min;
    const double height = candidate.z_max - candidate.z_min;
    // Fill over the occupied rows: a sparse tilt sweep leaves whole rows empty.
    const double fill =
        static_cast<double>(cells_in_rows) / std::max(1.0, (right_edge - left_edge + 1) * rows);
    // F(c_i, A, b_ADA, b_r): ADA width, robot height, both edges, a leaf reaching the floor.
    if (width < params.min_width_m || width > params.max_width_m) continue;
    if (height < params.min_height_m || candidate.z_min > 0) continue;
    if (std::min(candidate.left_edge_height, candidate.right_edge_height) <
        params.min_edge_height_m)
      continue;
    if (fill < params.min_fill) continue;
    Door& door = candidate.door;
    const double u_mid = 0.5 * (candidate.u_min + candidate.u_max);
    door.center = plane.at(u_mid, 0.5 * (candidate.z_min + candidate.z_max), region.offset);
    door.normal = plane.normal;
    door.width = width;
    door.height = height;
    door.corners = {plane.at(candidate.u_min, candidate.z_min, region.offset),
                    plane.at(candidate.u_max, candidate.z_min, region.offset),
                    plane.at(candidate.u_max, candidate.z_max, region.offset),
                    plane.at(candidate.u_min, candidate.z_max, region.offset)};
    // Fitness F: how rectangular the region is and how much of its height the edges cover.
    const double edges = std::min(candidate.left_edge_height, candidate.right_edge_height) / height;
    door.score = std::clamp(0.5 * std::min(1.0, fill) + 0.5 * std::min(1.0, edges), 0.0, 1.0);
    door.attributes = DoorAttributes{candidate.u_min,
                                     candidate.u_max,
                                     candidate.z_min,
                                     candidate.z_max,
                                     candidate.area,
                                     candidate.inliers,
                                     candidate.left_edge_height,
                                     candidate.right_edge_height,
                                     false};
    out.push_back(std::move(candidate));
  }
  return out;
}

namespace {

// State and opening angle: relative to the largest other plane near the leaf (its wall).
void classify_state(DoorCandidate& candidate, const std::vector<VerticalPlane>& planes,
                    const DoorParams& params) {
  Door& door = candidate.door;
  door.state = "closed";
  door.angle_deg = 0;
  if (!candidate.whole_plane) return;  // a region of its wall's own plane
  int wall = -1;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (static_cast<int>(k) == candidate.plane) continue;
    if (std::abs(planes[k].offset(door.center)) > params.wall_search_m) continue;
    if (wall < 0 ||
        planes[k].inliers.size() > planes[static_cast<std::size_t>(wall)].inliers.size())
      wall = static_cast<int>(k);
  }
  if (wall < 0) return;  // no wall seen: the angle cannot be measured
  if (door.attributes) door.attributes->wall_seen = true;
  const double cosine =
      std::min(1.0, std::abs(planes[static_cast<std::size_t>(wall)].normal.dot(door.normal)));
  door.angle_deg = std::acos(cosine) * 180.0 / kPi;
  if (door.angle_deg < params.closed_max_deg)
    door.state = "closed";
  else if (door.angle_deg <= params.open_min_deg)
    door.state = "ajar";
  else
    door.state = "open";
}

}  // namespace

std::vector<DoorCandidate> doors_from_clusters(const Scan& scan, const SurfacePoints& surface,
                                               const std::vector<std::vector<int>>& clusters,
                                               const DoorParams& params) {
  std::vector<std::vector<VerticalPlane>> per_cluster(clusters.size());
  tbb::parallel_for(std::size_t{0}, clusters.size(), [&](std::size_t k) {
    per_cluster[k] = fit_vertical_planes(surface.points, clusters[k], scan.viewpoint, params);
  });
  std::vector<VerticalPlane> planes;
  for (auto& list : per_cluster)
    for (auto& plane : list) planes.push_back(std::move(plane));

  std::vector<std::vector<DoorCandidate>> per_plane(planes.size());
  tbb::parallel_for(std::size_t{0}, planes.size(), [&](std::size_t k) {
    const VerticalPlane& plane = planes[k];
    // The plane's 2D bounds (section IV: "the inliers ... projected onto their respective
    // planes and a set of bounding 2D polygonal structures is estimated") are taken from the
    // full-resolution points on the plane, not from its inliers in P_Z: P_Z is a conservative
    // subset (a voxel needs a full neighbourhood for a normal), so a leaf's far edge seen
    // obliquely or from a sparse sweep, or a leaf split into several clusters (one scan line
    // band each), has no inliers over part of its extent, and a grid bounded by them cut the
    // leaf short (too narrow or too low for the ADA tests). The grid reaches one door width
    // beyond the inliers and up to the highest full-resolution point in that band.
    const Eigen::Vector3d u_axis = plane.u_axis();
    double u_lo = std::numeric_limits<double>::max(), u_hi = std::numeric_limits<double>::lowest();
    for (const int i : plane.inliers) {
      const double u = u_axis.dot(surface.points[static_cast<std::size_t>(i)].cast<double>());
      u_lo = std::min(u_lo, u);
      u_hi = std::max(u_hi, u);
    }
    // Whole cells beyond the inliers' first cell, so the cell lattice stays where the inliers put
    // it.
    const double reach = std::ceil(params.max_width_m / params.cell_m) * params.cell_m;
    u_lo -= params.surface.leaf_m + reach;
    u_hi += params.surface.leaf_m + reach;
    double z_hi = 0;
    for (const Eigen::Vector3f& point : scan.points) {
      const Eigen::Vector3d p = point.cast<double>();
      if (std::abs(plane.offset(p)) > params.band_m) continue;
      const double u = u_axis.dot(p);
      if (u >= u_lo && u <= u_hi) z_hi = std::max(z_hi, p.z());
    }
    // Seen at grazing incidence (median cos below min_grazing_cos), a leaf's far part is too
    // sparse for normals and clusters but its points still lie on the plane, at a few per
    // cell, and intensity / cos is no stable reflectivity: such a plane's grid counts
    // single-point cells and ignores reflectivity.
    std::vector<double> cosines;
    for (std::size_t i = 0; i < plane.inliers.size(); i += 5) {
      const Eigen::Vector3d p =
          surface.points[static_cast<std::size_t>(plane.inliers[i])].cast<double>();
      cosines.push_back(
          std::abs((scan.viewpoint.cast<double>() - p).normalized().dot(plane.normal)));
    }
    const auto mid = cosines.begin() + static_cast<std::ptrdiff_t>(cosines.size() / 2);
    std::nth_element(cosines.begin(), mid, cosines.end());
    const bool grazing = !cosines.empty() && *mid < params.min_grazing_cos;
    DoorParams local = params;
    if (grazing) local.min_cell_points = 1;
    const bool use_reflectivity = scan.has_intensity() && !grazing;
    const PlaneGrid grid = build_plane_grid(scan, plane, u_lo, u_hi, z_hi + params.cell_m, local);
    const auto regions = segment_plane_grid(grid, use_reflectivity, local);
    per_plane[k] =
        plane_door_candidates(grid, regions, plane, static_cast<int>(k), use_reflectivity, local);
  });
  std::vector<DoorCandidate> all;
  for (auto& list : per_plane)
    for (auto& candidate : list) {
      classify_state(candidate, planes, params);
      all.push_back(std::move(candidate));
    }
  // Ranked by fitness, then by distance to the viewpoint (the paper prefers the closest door).
  const Eigen::Vector3d viewpoint = scan.viewpoint.cast<double>();
  std::stable_sort(all.begin(), all.end(), [&](const DoorCandidate& a, const DoorCandidate& b) {
    if (std::abs(a.door.score - b.door.score) > 1e-6) return a.door.score > b.door.score;
    return (a.door.center - viewpoint).norm() < (b.door.center - viewpoint).norm();
  });
  // One door per place: a leaf can be both a region of its wall and a plane of its own.
  std::vector<DoorCandidate> kept;
  for (auto& candidate : all) {
    bool duplicate = false;
    for (const auto& other : kept) {
      const Eigen::Vector3d delta = candidate.door.center - other.door.center;
      duplicate = duplicate || delta.head<2>().norm() < 0.5 * other.door.width;
    }
    if (!duplicate) kept.push_back(std::move(candidate));
  }
  return kept;
}

std::vector<DoorCandidate> detect_doors(const Scan& scan, const DoorParams& params) {
  DoorParams local = params;
  SurfacePoints surface = vertical_surface_points(scan, local.surface);
  // A sparse sweep (e.g. 3 deg tilt steps at 3.5 m: 18 cm between scan lines) leaves one scan
  // line per 3x3x3 voxel neighbourhood, so no normal is defined: retry with a doubled leaf
  // (and clustering distance) while that gives almost no vertical surface.
  for (int retry = 0; retry < params.sparse_retries && !scan.points.empty() &&
                      static_cast<int>(surface.points.size()) < params.min_cluster_points;
       ++retry) {
    local.surface.leaf_m *= 2;
    local.cluster_tolerance_m *= 2;
    local.min_cluster_points = std::max(10, local.min_cluster_points / 4);
    local.min_plane_points = std::max(10, local.min_plane_points / 4);
    surface = vertical_surface_points(scan, local.surface);
  }
  const auto clusters =
      euclidean_clusters(surface.points, local.cluster_tolerance_m, local.min_cluster_points);
  return doors_from_clusters(scan, surface, clusters, local);
}

}  // namespace lintel::laser
