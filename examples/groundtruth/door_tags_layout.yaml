# Tag layout of sim/scenarios/door_tags_ground_truth.yaml, as it would be tape-measured on a real
# door (docs/groundtruth.md). Door frame: origin at the bottom-left corner of the tagged leaf face
# seen facing it (here the hinge-bottom corner), x right, y up, z out of the face. Offsets go from
# the named corner to the tag centre, positive into the leaf.
door: {id: door0, width: 0.89, height: 1.985, hinge: left}
family: tag36h11
sensor: color
tags:
  - {id: 0, size: 0.12, from: bottom_left, offset: [0.10, 0.11]}
  - {id: 1, size: 0.12, from: bottom_right, offset: [0.10, 0.11]}
  - {id: 2, size: 0.12, from: top_right, offset: [0.10, 0.12]}
  - {id: 3, size: 0.12, from: top_left, offset: [0.10, 0.12]}
  - {id: 4, size: 0.12, from: bottom_left, offset: [0.10, 0.99]}
  - {id: 5, size: 0.12, from: bottom_right, offset: [0.10, 0.99]}
  - {id: 6, size: 0.12, from: bottom_left, offset: [0.445, 0.11]}
  - {id: 7, size: 0.12, from: top_left, offset: [0.445, 0.12]}
# On the wall, in the door frame of the closed leaf: the wall face is 0.02 m proud of the leaf.
frame_tags:
  - {id: 20, size: 0.12, from: bottom_left, offset: [1.195, 0.49], z: 0.02}
  - {id: 21, size: 0.12, from: bottom_left, offset: [1.195, 1.49], z: 0.02}
  - {id: 22, size: 0.12, from: bottom_left, offset: [-0.305, 0.49], z: 0.02}
  - {id: 23, size: 0.12, from: bottom_left, offset: [-0.305, 1.49], z: 0.02}
detector: {decimation: 1, refine_edges: true}
smoothing_window: 5
