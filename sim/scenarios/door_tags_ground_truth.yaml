# AprilTag door ground truth (thesis section 3.4, "AprilTag based approach"; issue 7): a single
# push door, left hinge, opened 30 deg, with 8 tag36h11 tags (0.12 m) along the borders and
# corners of its front face (ids 0-7: four corners, mid-height on both edges, top and bottom
# middle) and 4 tags on the wall beside the opening (ids 20-23) as the closed reference for the
# hinge angle. An undistorted 1280x720 colour camera at 1 m looks at the door from 2.0-2.3 m,
# straight and 25 deg to either side (2 frames each). `lintel groundtruth` with
# examples/groundtruth/door_tags_layout.yaml recovers the door corners; the test
# also re-renders this scene at 0 and 60 deg.
name: door_tags_ground_truth
description: "push door opened 30 deg, 8 AprilTags on the leaf, 4 on the wall, colour camera at ~2 m"
rate_hz: 5
scene:
  floor: true
  walls:
    - id: wall
      start: [2.3, -2.5]
      end: [2.3, 2.5]
      height: 2.5
      thickness: 0.12
      material: white_wall
      openings:
        - id: doorway0
          offset: 2.05          # opening along 2.05..2.95 (y = -0.45..0.45)
          width: 0.9
          height: 2.0
          door: {id: door0, hinge: left, swing: push, angle_deg: 30, thickness: 0.04, inset: 0.02,
                 gap: 0.005, material: door}
  tags:
    # on the leaf: at = [across from the hinge edge, height above the floor]; leaf 0.89 x 1.985 m
    - {id: 0, size: 0.12, door: door0, at: [0.10, 0.12]}
    - {id: 1, size: 0.12, door: door0, at: [0.79, 0.12]}
    - {id: 2, size: 0.12, door: door0, at: [0.79, 1.875]}
    - {id: 3, size: 0.12, door: door0, at: [0.10, 1.875]}
    - {id: 4, size: 0.12, door: door0, at: [0.10, 1.0]}
    - {id: 5, size: 0.12, door: door0, at: [0.79, 1.0]}
    - {id: 6, size: 0.12, door: door0, at: [0.445, 0.12]}
    - {id: 7, size: 0.12, door: door0, at: [0.445, 1.875]}
    # on the wall beside the opening: at = [along from the wall start, height]
    - {id: 20, size: 0.12, wall: wall, at: [1.75, 0.5]}
    - {id: 21, size: 0.12, wall: wall, at: [1.75, 1.5]}
    - {id: 22, size: 0.12, wall: wall, at: [3.25, 0.5]}
    - {id: 23, size: 0.12, wall: wall, at: [3.25, 1.5]}
sensors:
  color:
    mount: {xyz: [0, 0, 1.0], rpy_deg: [-90, 0, -90]}
    intrinsics: {width: 1280, height: 720, fx: 700, fy: 700, cx: 639.5, cy: 359.5}
main_sensor: color
trajectory:
  type: grid
  target: [2.3, 0.0]
  normal_deg: 180
  frames_per_cell: 2
  cells: [[0, 2.0], [25, 2.3], [-25, 2.3]]
odometry: {x_sigma_per_sqrt_m: 0, y_sigma_per_sqrt_m: 0, yaw_sigma_deg_per_sqrt_m: 0}
