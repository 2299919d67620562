# The bundled default: a corridor wall with one open doorway and one closed door with a lever
# handle, seen by a Kinect-class depth camera (and an RGB camera) on a robot driving towards
# the wall. 20 frames at 10 Hz. `lintel sim` runs this when given no scenario.
name: default
description: "corridor wall with an open doorway and a closed lever-handle door; robot approaching"
frames: 20
rate_hz: 10

scene:
  walls:
    # The corridor wall 4 m ahead; walking from start to end its front face is on the left,
    # i.e. towards the robot (-x).
    - id: corridor
      start: [4.0, -3.5]
      end: [4.0, 3.5]
      height: 2.6
      thickness: 0.12
      openings:
        - id: doorway0          # open doorway with a casing
          offset: 2.1           # y from -1.4 to -0.5
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.015}
        - id: doorway1          # closed door, lever handle at 1.0 m (ADA 0.86-1.22 m)
          offset: 4.3           # y from 0.8 to 1.7
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.015}
          door:
            id: door0
            hinge: left
            swing: push
            angle_deg: 0
            inset: 0.02
            handle: {type: lever, height: 1.0, length: 0.12, standoff: 0.06}
    # The room behind the doorway, so depth through the opening is finite.
    - id: room_back
      start: [7.0, -3.5]
      end: [7.0, 3.5]
      height: 3.5
    - id: corridor_left
      start: [4.0, 3.5]
      end: [-1.0, 3.5]
      height: 2.6
  boxes:
    - id: bin
      center: [3.6, -2.6, 0.35]
      size: [0.4, 0.4, 0.7]
      yaw_deg: 10

sensors:
  depth:
    model: kinect
    mount: {xyz: [0.1, 0.0, 1.0], rpy_deg: [-95, 0, -90]}   # 5 deg down
    intrinsics: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
  color:
    mount: {xyz: [0.1, -0.025, 1.0], rpy_deg: [-95, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}

trajectory:
  type: approach
  from: [0.0, 0.1]
  to: [1.5, 0.1]

odometry: {x_sigma_per_sqrt_m: 0.005, y_sigma_per_sqrt_m: 0.005, yaw_sigma_deg_per_sqrt_m: 0.2}
