# Generic cloud nodes chained (docs/cloud_nodes.md): base frame, crop, voxel, outlier removal,
# the floor (plane perpendicular to z), then up to three walls (planes parallel to z) on what
# the floor left, each wall projected onto its plane and outlined by its hull; beside it the
# normal chain of the laser paper (Rusu et al., section IV-A): normals, vertical-normal
# filter, clusters split at creases, an upright PCA box per cluster.
#   lintel sim sim/scenarios/laser_closed_door.yaml --out /tmp/closed_door
#   lintel run pipelines/examples/cloud_planes.yaml --input /tmp/closed_door --output walls.jsonl
# The results' `cloud` field summarises the wall inliers (count and extent).
version: 1
name: cloud_planes
doc: Floor and wall planes, wall outlines and vertical-surface clusters from one cloud.
vars:
  leaf_m: 0.03
  range_m: 5.0
  estimator: msac   # ransac | msac | rmsac | mlesac | lmeds | prosac
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.pcd_source
  params: {point_type: xyz}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
  - id: crop
    type: cloud.crop_box
    params:
      min: [0.0, -3.0, -0.1]   # keeps the floor: it is fitted below
      max: ["${range_m}", 3.0, 2.6]
    inputs: {cloud: to_base.cloud}
  - id: voxel
    type: cloud.voxel_downsample
    params: {leaf_m: "${leaf_m}"}
    inputs: {cloud: crop.cloud}
  - id: denoise
    type: cloud.outlier_removal
    params: {method: statistical, mean_k: 12, stddev_mul: 2.5}
    inputs: {cloud: voxel.cloud}
  - id: floor
    type: cloud.fit_plane
    params: {model: perpendicular, axis: [0, 0, 1], eps_angle_deg: 5, estimator: "${estimator}",
             distance_threshold_m: 0.03, min_inliers: 50}
    inputs: {cloud: denoise.cloud}
  - id: walls
    type: cloud.fit_plane
    params: {model: parallel, axis: [0, 0, 1], eps_angle_deg: 5, estimator: "${estimator}",
             distance_threshold_m: 0.03, max_planes: 3, min_inliers: 100}
    inputs: {cloud: floor.outliers}
  - id: on_wall
    type: cloud.project_plane
    params: {plane_index: 0}
    inputs: {cloud: walls.inliers, planes: walls.planes}
  - id: outline
    type: cloud.hull
    params: {type: convex}
    inputs: {cloud: on_wall.cloud}
  - id: normals
    type: cloud.normals
    params: {method: radius, radius_m: 0.08}
    inputs: {cloud: denoise.cloud, sensor_pose: input.T_base_sensor}
  - id: vertical
    type: cloud.normal_filter
    params: {axis: [0, 0, 1], mode: perpendicular, max_angle_deg: 15}
    inputs: {cloud: normals.cloud}
  - id: surfaces
    type: cloud.euclidean_clusters
    params: {tolerance_m: 0.08, min_points: 30, max_normal_angle_deg: 20}
    inputs: {cloud: vertical.cloud}
  - id: boxes
    type: cloud.oriented_box
    params: {upright: true}
    inputs: {cloud: surfaces.cloud, clusters: surfaces.clusters}
outputs:
  cloud: walls.inliers
