# Close-range hand-held RGB-D (phone LiDAR, Record3D-style recordings): a slow sweep along the leaf at 0.5 m from the latch side towards the middle and back, hand-held phone LiDAR; the door is never whole in view.
# Scored with `lintel eval --metrics tracking --target door_target` (docs/accuracy.md,
# close-range suite; scripts/accuracy.sh closerange).
name: handheld_leaf_sweep
description: "a slow sweep along the leaf at 0.5 m from the latch side towards the middle and back, hand-held phone LiDAR; the door is never whole in view"
frames: 120
rate_hz: 60
scene:
  walls:
    - id: wall
      start: [1.0, -3.0]
      end: [1.0, 3.0]
      height: 2.5
      openings:
        - id: doorway             # the target door, y from -0.45 to 0.45, leaf at x = 0.96
          offset: 2.55
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_target, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
    - {id: behind, start: [-3.0, 3.0], end: [-3.0, -3.0], height: 2.5}

sensors:   # iPhone-class LiDAR RGB-D in portrait, colour at half the phone's 1440x1920
  depth:
    model: lidar
    mount: {xyz: [0.0, 0.0, 1.05], rpy_deg: [-98, 0, -90]}
    intrinsics: {width: 192, height: 256, fx: 212, fy: 212, cx: 95.5, cy: 127.5}
  color:
    mount: {xyz: [0.0, 0.0, 1.05], rpy_deg: [-98, 0, -90]}
    intrinsics: {width: 720, height: 960, fx: 795, fy: 795, cx: 359.5, cy: 479.5}
odometry:   # visual-inertial drift of a phone: ~1-2 cm over the sequence
  x_sigma_per_sqrt_m: 0.015
  y_sigma_per_sqrt_m: 0.015
  yaw_sigma_deg_per_sqrt_m: 0.3
trajectory:   # 0.5 m from the leaf, across from beside the lever to the leaf's middle and back
  type: waypoints
  poses:
    - [0.46, -0.40, 0]
    - [0.46, 0.05, -4]
    - [0.46, -0.40, 0]
