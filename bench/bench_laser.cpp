// Laser door + handle detection (Rusu et al. 2009, sections IV-V) on one dense tilting-laser
// scan, lintel's nodes/laser steps against a straightforward PCL chain of the paper's steps
// in the same process: pcl::VoxelGrid, pcl::NormalEstimation with the full cloud as search
// surface (radius 4.5 cm, the 3x3x3-voxel neighbourhood of lintel's voxel hash), the
// perpendicular-to-Z filter, pcl::EuclideanClusterExtraction (kd-tree). Both then run the
// same plane fits, plane decomposition and handle detection, so they must report the same
// doors; the benchmark fails if they do not.
//
//   build/lintel sim sim/scenarios/laser_bench_dense.yaml --out /tmp/laser_bench_dense
//   LINTEL_LASER_SCAN=/tmp/laser_bench_dense/cloud/000000.pcd build/bench_laser
//
// The scan is in the laser frame; it is moved to the base frame (laser at 1.2 m) and cropped
// as pipelines/pr2_tilting_laser.yaml does. Counters: points, doors, handles.
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "nodes/laser/door_candidates.hpp"
#include "nodes/laser/handle_detection.hpp"

namespace {

using namespace lintel;
using namespace lintel::laser;

struct Input {
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZI>};
  Scan scan;
};

const Input& input() {
  static const Input in = [] {
    Input result;
    const char* path = std::getenv("LINTEL_LASER_SCAN");
    if (path == nullptr)
      throw std::runtime_error("set LINTEL_LASER_SCAN to a laser PCD (see header)");
    pcl::PointCloud<pcl::PointXYZI> raw;
    if (pcl::io::loadPCDFile(path, raw) != 0)
      throw std::runtime_error("cannot read LINTEL_LASER_SCAN");
    result.scan.viewpoint = Eigen::Vector3f(0, 0, 1.2f);
    for (auto p : raw) {
      p.z += 1.2f;  // T_base_sensor: laser 1.2 m above the base
      if (!std::isfinite(p.x) || p.x < 0 || p.x > 5 || std::abs(p.y) > 3 || p.z < 0.02f ||
          p.z > 2.6f)
        continue;
      result.cloud->push_back(p);
      result.scan.points.emplace_back(p.x, p.y, p.z);
      result.scan.intensity.push_back(p.intensity);
    }
    return result;
  }();
  return in;
}

Handles handles_of(const Scan& scan, const std::vector<DoorCandidate>& doors) {
  Handles out;
  for (const auto& d : doors)
    if (const auto h = detect_handle(scan, d.door, HandleParams{})) out.push_back(h->handle);
  return out;
}

std::vector<DoorCandidate> lintel_doors(const Scan& scan) {
  return detect_doors(scan, DoorParams{});
}

std::vector<DoorCandidate> pcl_doors(const Input& in) {
  const DoorParams params;
  pcl::PointCloud<pcl::PointXYZI>::Ptr down(new pcl::PointCloud<pcl::PointXYZI>);
  pcl::VoxelGrid<pcl::PointXYZI> grid;
  grid.setInputCloud(in.cloud);
  const auto leaf = static_cast<float>(params.surface.leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*down);
  pcl::NormalEstimation<pcl::PointXYZI, pcl::Normal> estimation;
  estimation.setInputCloud(down);
  estimation.setSearchSurface(in.cloud);
  estimation.setSearchMethod(
      pcl::search::KdTree<pcl::PointXYZI>::Ptr(new pcl::search::KdTree<pcl::PointXYZI>));
  estimation.setRadiusSearch(1.5 * params.surface.leaf_m);
  estimation.setViewPoint(0, 0, 1.2f);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  const double max_nz = std::sin(params.surface.vertical_tolerance_deg * 3.14159265358979 / 180);
  SurfacePoints surface;
  pcl::PointCloud<pcl::PointXYZ>::Ptr vertical(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < down->size(); ++i) {
    const auto& n = normals[i];
    if (!std::isfinite(n.normal_z) || std::abs(n.normal_z) > max_nz) continue;
    surface.points.emplace_back((*down)[i].x, (*down)[i].y, (*down)[i].z);
    surface.normals.emplace_back(n.normal_x, n.normal_y, n.normal_z);
    vertical->push_back(pcl::PointXYZ((*down)[i].x, (*down)[i].y, (*down)[i].z));
  }
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setInputCloud(vertical);
  extraction.setSearchMethod(
      pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  extraction.setClusterTolerance(params.cluster_tolerance_m);
  extraction.setMinClusterSize(params.min_cluster_points);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<int>> clusters;
  for (const auto& c : found) clusters.emplace_back(c.indices.begin(), c.indices.end());
  return doors_from_clusters(in.scan, surface, clusters, params);
}

void check_equal(const std::vector<DoorCandidate>& a, const std::vector<DoorCandidate>& b) {
  bool same = a.size() == b.size();
  for (std::size_t i = 0; same && i < a.size(); ++i)
    same = (a[i].door.center - b[i].door.center).norm() < 0.03 &&
           std::abs(a[i].door.width - b[i].door.width) < 0.05;
  if (!same) {
    std::cerr << "lintel and PCL baseline disagree: " << a.size() << " vs " << b.size()
              << " doors\n";
    std::exit(1);
  }
}

// Door + handle with the given door finder; the handle step is the same for both chains.
template <class FindDoors>
void run_doors_and_handles(benchmark::State& state, const Input& in, FindDoors find_doors) {
  std::size_t doors = 0, handles = 0;
  for (auto _ : state) {
    const auto found = find_doors();
    const auto h = handles_of(in.scan, found);
    doors = found.size();
    handles = h.size();
    benchmark::DoNotOptimize(h.data());
  }
  state.counters["points"] = static_cast<double>(in.scan.points.size());
  state.counters["doors"] = static_cast<double>(doors);
  state.counters["handles"] = static_cast<double>(handles);
}

void BM_LaserLintel(benchmark::State& state) {
  const Input& in = input();
  check_equal(lintel_doors(in.scan), pcl_doors(in));
  run_doors_and_handles(state, in, [&] { return lintel_doors(in.scan); });
}

void BM_LaserPclBaseline(benchmark::State& state) {
  const Input& in = input();
  run_doors_and_handles(state, in, [&] { return pcl_doors(in); });
}

// lintel's stages one by one, to see where the time goes.
void BM_StageSurface(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(vertical_surface_points(input().scan, SurfaceParams{}));
}
void BM_StageClusters(benchmark::State& state) {
  const auto surface = vertical_surface_points(input().scan, SurfaceParams{});
  for (auto _ : state) benchmark::DoNotOptimize(euclidean_clusters(surface.points, 0.06, 60));
}
void BM_StagePlanesAndRegions(benchmark::State& state) {
  const auto surface = vertical_surface_points(input().scan, SurfaceParams{});
  const auto clusters = euclidean_clusters(surface.points, 0.06, 60);
  for (auto _ : state)
    benchmark::DoNotOptimize(doors_from_clusters(input().scan, surface, clusters, DoorParams{}));
}
void BM_StageHandles(benchmark::State& state) {
  const auto doors = lintel_doors(input().scan);
  for (auto _ : state) benchmark::DoNotOptimize(handles_of(input().scan, doors));
}
BENCHMARK(BM_StageSurface)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageClusters)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StagePlanesAndRegions)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageHandles)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LaserLintel)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_LaserPclBaseline)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
