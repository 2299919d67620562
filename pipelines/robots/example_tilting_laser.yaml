# A robot with one tilting laser 1.2 m above the floor, looking forward: the sensor of the
# bundled example (examples/doorway_scan). Use it for bare PCD files recorded in the
# sensor frame:
#   lintel run --robot example_tilting_laser --input scan.pcd --output results.jsonl
robot: example_tilting_laser
doc: Tilting 2D laser at 1.2 m, level, facing forward.
pipeline: ../cloud_preprocess.yaml
sensors:
  tilting_laser: {xyz: [0.0, 0.0, 1.2], rpy_deg: [0, 0, 0]}
vars:
  point_type: xyzi
set:
  voxel.leaf_m: 0.02
