# Laser paper (Rusu et al. 2009), section VII / Table I-II: a plain wall with two pilasters 0.9 m apart: respects a door's geometric constraints but is no door (Table I a).
# A PR2-style tilting laser views the door from several angles (one sweep per viewpoint).
name: laser_door_like_wall
description: "a plain wall with two pilasters 0.9 m apart: respects a door's geometric constraints but is no door (Table I a)"
rate_hz: 0.1
scene:
  walls:
    - id: wall
      start: [0.0, -5.0]
      end: [0.0, 5.0]
      height: 2.5
      material: wall
    - {id: room_back, start: [4.0, -5.0], end: [4.0, 5.0], height: 2.5}
  boxes:
    - {id: pilaster_left, center: [-0.08, 0.5, 1.25], size: [0.05, 0.08, 2.5], material: wall}
    - {id: pilaster_right, center: [-0.08, -0.5, 1.25], size: [0.05, 0.08, 2.5], material: wall}
sensors:
  laser:    # PR2-like tilting Hokuyo UTM-30LX at 1.2 m
    mount: {xyz: [0.0, 0.0, 1.2], rpy_deg: [0, 0, 0]}
    tilt_min_deg: -30
    tilt_max_deg: 40
    tilt_step_deg: 0.5
trajectory:
  type: grid
  target: [-0.06, 0.0]
  normal_deg: 180
  frames_per_cell: 1
  cells: [[0, 2.0], [30, 2.0], [-30, 2.0], [0, 3.0]]
