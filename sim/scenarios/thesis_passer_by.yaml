# Door state estimation thesis (Kalman filter), chapter 3.5.1 scenario: scenario 2: a person walks between the robot and the target door.
name: thesis_passer_by
description: "scenario 2: a person walks between the robot and the target door"
frames: 60
rate_hz: 10
scene:
  walls:
    - id: corridor
      start: [3.0, -6.0]
      end: [3.0, 6.0]
      height: 2.6
      openings:
        - id: doorway_left        # interfering door of similar size
          offset: 3.0
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_left, hinge: right, inset: 0.02, handle: {type: lever, height: 1.05}}
        - id: doorway_target      # the target door, y from -0.45 to 0.45
          offset: 5.55
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_target, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
        - id: doorway_right       # interfering door
          offset: 8.1
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door_right, hinge: left, swing: pull, angle_deg: 30, handle: {type: knob, height: 0.95}}
    - {id: room_back, start: [6.0, -6.0], end: [6.0, 6.0], height: 2.6}
    - {id: behind_robot, start: [-4.0, 6.0], end: [-4.0, -6.0], height: 2.6}
  occluders:
    - {id: passer_by, waypoints: [[1.8, -3.0], [1.8, 3.0]], speed: 1.2, loop: false}
sensors:
  depth:      # Intel RealSense L515 (time of flight), as in the thesis (section 3.1)
    model: tof
    mount: {xyz: [0.2, 0.0, 0.8], rpy_deg: [-95, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 460, fy: 460, cx: 319.5, cy: 239.5}
  color:
    mount: {xyz: [0.2, 0.0, 0.8], rpy_deg: [-95, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 460, fy: 460, cx: 319.5, cy: 239.5}
    blur_samples: 1
trajectory:
  type: static
  pose: [0.0, 0.0, 0.0]
