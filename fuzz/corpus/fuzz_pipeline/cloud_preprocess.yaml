# The first stage of every 3D door pipeline: sensor frame -> base frame, crop to the space
# in front of the robot (above the floor), voxel-downsample.
#   lintel run pipelines/cloud_preprocess.yaml --input examples/doorway_scan --output results.jsonl
# --input takes a .pcd file, a folder of .pcd files or a dataset folder (docs/formats.md).
version: 1
name: cloud_preprocess
doc: Transforms a cloud into the base frame, crops it and voxel-downsamples it.
vars:
  leaf_m: 0.02
  range_m: 6.0
  point_type: xyz   # xyzi keeps laser intensity (the tilting-laser profile sets it)
max_in_flight: 8
on_error: skip
source:
  id: input
  type: io.pcd_source
  params:
    point_type: ${point_type}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
  - id: crop
    type: cloud.crop_box
    params:
      min: [0.0, -3.0, 0.02]   # 2 cm above the floor: drops floor points
      max: ["${range_m}", 3.0, 2.5]
    inputs: {cloud: to_base.cloud}
  - id: voxel
    type: cloud.voxel_downsample
    params:
      leaf_m: ${leaf_m}
    inputs: {cloud: crop.cloud}
outputs:
  cloud: voxel.cloud
