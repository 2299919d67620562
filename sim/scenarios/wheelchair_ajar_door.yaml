# Wheelchair paper, end of section III: a partly open door must be rejected ("the search volume
# could simply be extended in the direction of the normal"). One 0.9 m doorway whose door is
# open 30 degrees (ajar: ignored by `lintel eval`, so any detection of it shows up only as
# a prediction, not a TP) beside an empty 0.9 m opening (counted), seen from 0-45 degrees.
name: wheelchair_ajar_door
description: "ajar door (30 deg) beside an empty opening: the ajar one must not be reported"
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
          door: {id: door0, hinge: right, swing: push, angle_deg: 30, handle: {type: lever}}
        - id: doorway1
          offset: 6.550
          width: 0.9
          height: 2.05
          casing: {width: 0.07, depth: 0.02}
    - {id: room_back, start: [4.5, -6.0], end: [4.5, 6.0], height: 2.6}
sensors:
  depth:
    model: kinect
    mount: {xyz: [0.3, 0.0, 0.9], rpy_deg: [-95, 0, -90]}
trajectory:
  type: grid
  target: [-0.06, 0.0]
  normal_deg: 180
  frames_per_cell: 5
  cells: [[0, 3.0], [20, 3.0], [45, 3.0]]
