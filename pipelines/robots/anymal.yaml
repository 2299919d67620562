# ANYbotics ANYmal with an Intel RealSense L515 looking forward from the front of the body, as in
# the Kalman door thesis (section 3.1; thesis_approach_incomplete_door and the other thesis_*
# scenarios of sim/scenarios/): the colour camera's optical frame 0.2 m ahead of the base, 0.8 m
# above the floor, pitched 5 degrees down. The pose overrides the dataset's own sensor pose, so
# use the profile for recordings whose sensor.yaml does not give it:
#   lintel run --robot anymal --input recording --output results.jsonl   # boxes: recording/labels/
robot: anymal
doc: RealSense L515 on ANYmal, 0.8 m up, 5 deg down; RGB-D Kalman door tracking.
pipeline: ../anymal_rgbd_kalman.yaml
sensors:
  color: {xyz: [0.2, 0.0, 0.8], rpy_deg: [-95, 0, -90]}
vars:
  strategy: conservative
set: {}
# On a ROS bag or live (lintel ros --robot anymal): the ros.rgbd_source's topics and tf frames
# (docs/ros.md). The simulator's bags use these names too.
ros:
  color_topic: /camera/color/image_raw
  depth_topic: /camera/depth/image_raw
  base_frame: base_link
  world_frame: odom
