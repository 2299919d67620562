# Stereo door detection poster (DRC): beyond the working range the poster reports (0.3-2 m,
# "not reliable outside this range"). A stereo pair approaches from 4.2 m to 1.2 m a wall with
# two doors: a closed lever door straight ahead and, 1.6 m to its left, a door ajar by 25°.
name: stereo_far_range
description: "stereo pair approaching a closed door and a door ajar 25 deg from 4.2 m to 1.2 m"
frames: 30
rate_hz: 10
scene:
  walls:
    - id: wall
      start: [4.5, -4.0]
      end: [4.5, 4.0]
      height: 2.6
      openings:
        - id: doorway0
          offset: 3.55
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door0, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
        - id: doorway1
          offset: 1.95
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door1, hinge: right, swing: push, angle_deg: 25, inset: 0.02,
                 handle: {type: lever, height: 1.0}}
sensors:
  stereo:
    mount: {xyz: [0.0, 0.06, 1.0], rpy_deg: [-90, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 400, fy: 400, cx: 319.5, cy: 239.5}
    baseline: 0.12
trajectory:
  type: approach
  from: [0.3, 0.0]
  to: [3.3, 0.0]
