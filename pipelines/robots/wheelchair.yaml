# A powered wheelchair with a Kinect-class depth camera 0.9 m above the floor, 0.3 m ahead of
# the base origin, pitched 5 degrees down (the simulator's wheelchair_table1_* scenarios).
# Use it for bare PCD files recorded in the camera's optical frame:
#   lintel run --robot wheelchair --input cloud.pcd --output results.jsonl
robot: wheelchair
doc: Kinect at 0.9 m on a wheelchair, optical frame, looking forward 5 deg down.
pipeline: ../wheelchair_kinect.yaml
sensors:
  kinect: {xyz: [0.3, 0.0, 0.9], rpy_deg: [-95, 0, -90]}
vars: {}
set: {}
