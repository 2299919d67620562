// Registers the cloud family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace cloud {
graph::NodeSpec crop_box_spec();            // crop_box.cpp
graph::NodeSpec voxel_downsample_spec();    // voxel_downsample.cpp
graph::NodeSpec transform_spec();           // transform.cpp
graph::NodeSpec octree_downsample_spec();   // octree_downsample.cpp
graph::NodeSpec normals_spec();             // normals.cpp
graph::NodeSpec normal_filter_spec();       // normal_filter.cpp
graph::NodeSpec euclidean_clusters_spec();  // euclidean_clusters.cpp
graph::NodeSpec fit_plane_spec();           // fit_plane.cpp
graph::NodeSpec fit_line_spec();            // fit_line.cpp
graph::NodeSpec outlier_removal_spec();     // outlier_removal.cpp
graph::NodeSpec project_plane_spec();       // project_plane.cpp
graph::NodeSpec hull_spec();                // hull.cpp
graph::NodeSpec oriented_box_spec();        // oriented_box.cpp
}  // namespace cloud

void register_cloud(graph::Registry& registry) {
  registry.add(cloud::crop_box_spec());
  registry.add(cloud::voxel_downsample_spec());
  registry.add(cloud::transform_spec());
  registry.add(cloud::octree_downsample_spec());
  registry.add(cloud::normals_spec());
  registry.add(cloud::normal_filter_spec());
  registry.add(cloud::euclidean_clusters_spec());
  registry.add(cloud::fit_plane_spec());
  registry.add(cloud::fit_line_spec());
  registry.add(cloud::outlier_removal_spec());
  registry.add(cloud::project_plane_spec());
  registry.add(cloud::hull_spec());
  registry.add(cloud::oriented_box_spec());
}

}  // namespace lintel
