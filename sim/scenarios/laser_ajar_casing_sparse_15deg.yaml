# Laser paper (Rusu et al. 2009), section VII / Table I-II: door ajar by 15 deg, its leaf recessed 3 cm in a 1.5 cm casing, swept with 1 deg tilt steps (5 cm between scan lines at 3 m), seen from 1.5-3 m and up to 25 deg off-axis
# A PR2-style tilting laser views the door from several angles and distances (one sweep per viewpoint).
name: laser_ajar_casing_sparse_15deg
description: "door ajar by 15 deg, its leaf recessed 3 cm in a 1.5 cm casing, swept with 1 deg tilt steps (5 cm between scan lines at 3 m), seen from 1.5-3 m and up to 25 deg off-axis"
rate_hz: 0.1
scene:
  walls:
    - id: wall
      start: [0.0, -5.0]
      end: [0.0, 5.0]
      height: 2.5
      material: wall
      openings:
        - id: doorway0
          offset: 4.550
          width: 0.9
          height: 2.0
          casing: {width: 0.07, depth: 0.015}
          door: {id: door0, hinge: left, swing: push, angle_deg: 15, inset: 0.03, handle: {type: lever, height: 0.95, length: 0.12, standoff: 0.06}}
    - {id: room_back, start: [4.0, -5.0], end: [4.0, 5.0], height: 2.5}
sensors:
  laser:    # PR2-like tilting Hokuyo UTM-30LX at 1.2 m
    mount: {xyz: [0.0, 0.0, 1.2], rpy_deg: [0, 0, 0]}
    tilt_min_deg: -30
    tilt_max_deg: 40
    tilt_step_deg: 1.0
trajectory:
  type: grid
  target: [-0.06, 0.0]
  normal_deg: 180
  frames_per_cell: 1
  cells: [[10, 2.0], [0, 2.0], [-10, 2.0], [25, 2.0], [-25, 2.0], [0, 1.5], [15, 2.5], [-15, 3.0], [10, 3.0]]
