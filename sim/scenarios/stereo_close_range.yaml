# Stereo door detection poster (DRC): a stereo pair approaching a door from 2 m to 0.3 m, the
# working range the poster reports.
name: stereo_close_range
description: "stereo pair approaching a closed door with a lever handle from 2.0 m to 0.3 m"
frames: 30
rate_hz: 10
scene:
  walls:
    - id: wall
      start: [2.5, -4.0]
      end: [2.5, 4.0]
      height: 2.6
      openings:
        - id: doorway0
          offset: 3.55
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door0, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
sensors:
  stereo:
    mount: {xyz: [0.0, 0.06, 1.0], rpy_deg: [-90, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 400, fy: 400, cx: 319.5, cy: 239.5}
    baseline: 0.12
trajectory:
  type: approach
  from: [0.44, 0.0]
  to: [2.14, 0.0]
