# Wheelchair paper (Derry & Argall), the full viewpoint grid its Table I samples: offset angles
# 0-75 degrees in 15 degree steps x distances 1.8, 3.0 and 4.2 m (the paper's effective range,
# section V), one 0.9 m doorway with its door open 90 degrees in a white wall. The Table I
# scenarios cover 13 of these cells unevenly (one cell at 75 degrees); this one covers them all,
# 5 frames per cell. Same wall, sensor and room as wheelchair_table1_single_door_white_wall.
name: wheelchair_grid_single_door
description: "one single door (white wall, door open), offsets 0-75 deg x 1.8-4.2 m"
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
          offset: 5.550
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.02}
          door: {id: door0, hinge: right, swing: push, angle_deg: 90, handle: {type: lever}}
    - {id: room_back, start: [4.5, -6.0], end: [4.5, 6.0], height: 2.6}
sensors:
  depth:
    model: kinect
    mount: {xyz: [0.3, 0.0, 0.9], rpy_deg: [-95, 0, -90]}   # Kinect on a wheelchair, 5 deg down
trajectory:
  type: grid
  target: [-0.06, 0.0]
  normal_deg: 180
  frames_per_cell: 5
  offsets_deg: [0, 15, 30, 45, 60, 75]
  distances: [1.8, 3.0, 4.2]
