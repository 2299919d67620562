list(APPEND LINTEL_NODE_SOURCES
  cloud/crop_box.cpp
  cloud/voxel_downsample.cpp
  cloud/transform.cpp
  cloud/octree_downsample.cpp
  cloud/normals.cpp
  cloud/normal_filter.cpp
  cloud/euclidean_clusters.cpp
  cloud/sac.cpp
  cloud/fit_plane.cpp
  cloud/fit_line.cpp
  cloud/outlier_removal.cpp
  cloud/project_plane.cpp
  cloud/hull.cpp
  cloud/oriented_box.cpp
  cloud/register.cpp
  common/cloud_models.cpp)
