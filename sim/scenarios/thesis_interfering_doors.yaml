# Door state estimation thesis (Kalman filter), interfering doors: two similar closed doors
# (same size, casing, lever handle) side by side, centres 1.4 m apart. The robot approaches the
# target door at an angle (~36 deg to the wall normal) while keeping the other door in view,
# so a tracker must not swap them.
name: thesis_interfering_doors
description: "two similar doors 1.4 m apart; the target approached at an angle, the other stays in view"
frames: 30
rate_hz: 10
scene:
  walls:
    - id: corridor              # front face towards the robot (-x), x = 3.94
      start: [4.0, -4.0]
      end: [4.0, 4.0]
      height: 2.6
      openings:
        - id: doorway_target    # y from -0.4 to 0.5
          offset: 3.6
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_target, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
        - id: doorway_other     # y from 1.0 to 1.9: centres 1.4 m apart
          offset: 5.0
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_other, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
    - {id: room_back, start: [7.0, -4.0], end: [7.0, 4.0], height: 2.6}
sensors:
  depth:
    model: kinect
    mount: {xyz: [0.1, 0.0, 1.0], rpy_deg: [-95, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
  color:
    mount: {xyz: [0.1, -0.025, 1.0], rpy_deg: [-95, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
trajectory:
  type: approach
  from: [0.5, -1.8]
  to: [2.3, -0.5]
  look_at: [4.0, 0.5]           # between the doors, nearer the target: both stay in view
odometry: {x_sigma_per_sqrt_m: 0.005, y_sigma_per_sqrt_m: 0.005, yaw_sigma_deg_per_sqrt_m: 0.2}
