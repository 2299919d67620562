# Wheelchair paper (Derry & Argall), Table I: "two single doors (one closed)".
# One viewpoint per (offset angle, distance) cell, 15 frames each (the paper's 15 frames per
# cell at 1 Hz); the Kinect at 0.9 m looks at the doorway centre from `offset` degrees off the
# wall normal. Wall along y at x = 0, front face (x = -0.06) towards the robot.
name: wheelchair_table1_two_doors_one_closed
description: "two single doors (one closed)"
rate_hz: 1
scene:
  walls:
    - id: wall
      start: [0.0, -6.0]
      end: [0.0, 6.0]
      height: 2.6
      material: white_wall
      openings:
        - id: doorway0
          offset: 4.550
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.02}
          door: {id: door0, hinge: right, swing: push, angle_deg: 90, handle: {type: lever}}
        - id: doorway1
          offset: 6.550
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.02}
          door: {id: door1, hinge: left, swing: push, angle_deg: 0, inset: 0.03, handle: {type: lever}}
    - {id: room_back, start: [4.5, -6.0], end: [4.5, 6.0], height: 2.6}
sensors:
  depth:
    model: kinect
    mount: {xyz: [0.3, 0.0, 0.9], rpy_deg: [-95, 0, -90]}   # Kinect on a wheelchair, 5 deg down
trajectory:
  type: grid
  target: [-0.06, 0.0]
  normal_deg: 180
  frames_per_cell: 15
  cells: [[0, 2.7], [0, 4.2], [45, 3.5], [60, 2.7]]
