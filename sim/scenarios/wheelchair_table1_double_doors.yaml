# Wheelchair paper (Derry & Argall), Table I: "double doors (one leaf shut: a non-uniform frame)".
# One viewpoint per (offset angle, distance) cell, 15 frames each (the paper's 15 frames per
# cell at 1 Hz); the Kinect at 0.9 m looks at the doorway centre from `offset` degrees off the
# wall normal. Wall along y at x = 0, front face (x = -0.06) towards the robot. The passable
# doorway in the ground truth is the open leaf's half (docs/sim.md), 0.87 m clear of the open
# leaf: above the paper's 0.82 m minimum, as the paper's double door must have been (found in
# 44 of 45 frames).
name: wheelchair_table1_double_doors
description: "double doors (one leaf shut: a non-uniform frame)"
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
          offset: 5.085     # two 0.915 m (36 in) leaves, centred on y = 0
          width: 1.83
          height: 2.05
          casing: {width: 0.07, depth: 0.02}
          door: {id: door0, double: true, second_id: door0b, hinge: left, swing: push, angle_deg: 90, second_angle_deg: 0, handle: {type: lever}}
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
  cells: [[0, 3.1], [20, 3.1], [50, 3.1]]
