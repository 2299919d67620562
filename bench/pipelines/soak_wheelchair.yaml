# Soak test (bench/bench_soak.cpp, docs/robustness.md): the wheelchair doorway pipeline
# (pipelines/wheelchair_kinect.yaml: depth cloud -> base frame -> doorway.detect -> results
# file) over a small simulated dataset played `repeat` times, e.g. 100,000 frames.
#   ./build/bench_soak --frames 100000
version: 1
name: soak_wheelchair
vars:
  dataset: ""
  repeat: 1
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.dataset_source
  params: {path: "${dataset}", point_type: xyz, repeat: "${repeat}"}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
  - id: detect
    type: doorway.detect
    params: {min_width_m: 0.82, max_width_m: 1.64, stripe_height_m: 1.0}
    inputs: {cloud: to_base.cloud, T_base_sensor: input.T_base_sensor}
outputs:
  doorways: detect.doorways
