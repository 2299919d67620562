version: 1
name: atlas_stereo
doc: >
  DRC Atlas stereo door detection (../shared/papers/stereo-door-detection-drc.md, docs/stereo.md):
  the 2D stage on the left image (equalisation, bilateral filter, Canny, probabilistic Hough,
  near-vertical segments), SGBM disparity reprojected to 3D, 3D edge lines by RANSAC paired at a
  door's width (+-5 cm), merged, validated along the diagonals, voted over a sliding window of
  10 frames in the world frame; in each voted door the handle by colour growth on the latch
  side (poster D), placed in 3D from the stereo points. Writes the voted doors with their
  handles (base frame), the handles, and door and handle boxes in the left image.
  --var overlay_dir=DIR draws edges, line pairs, boxes and the 3D doors over each left image.
vars:
  min_width_m: 0.8
  max_width_m: 1.0
  width_tolerance_m: 0.05
  window: 10
  min_votes: 5
  hinge_side: unknown   # as seen in the image; unknown searches both sides for the handle
  overlay_dir: ""       # a folder switches the overlay pictures on
max_in_flight: 4
source:
  id: input
  type: io.stereo_source
nodes:
  - id: equalize
    type: image.equalize
    params: {method: global}
    inputs: {image: input.left}
  - id: smooth
    type: image.bilateral
    inputs: {image: equalize.image}
  - id: edges
    type: image.canny
    inputs: {image: smooth.image}
  - id: lines
    type: image.hough_lines
    inputs: {edges: edges.edges}
  - id: disparity
    type: stereo.disparity
    params: {num_disparities: 96, block_size: 5, downscale: 2, mode: sgbm_3way}
    inputs: {left: input.left, right: input.right, stereo: input.stereo}
  - id: door_lines
    type: stereo.door_lines
    params:
      min_width_m: ${min_width_m}
      max_width_m: ${max_width_m}
      width_tolerance_m: ${width_tolerance_m}
    inputs: {vertical: lines.vertical, horizontal: lines.horizontal, image: input.left,
             disparity: disparity.disparity, stereo: input.stereo}
  - id: vote
    type: stereo.vote
    params:
      window: ${window}
      min_votes: ${min_votes}
    inputs: {doors: door_lines.doors, candidates: door_lines.candidates,
             T_world_base: input.T_world_base}
  - id: handle
    type: image.handle_grow
    params: {hinge_side: "${hinge_side}"}
    inputs: {image: input.left, candidates: vote.candidates, doors: vote.doors,
             disparity: disparity.disparity, stereo: input.stereo}
  - id: boxes
    type: image.merge_boxes
    inputs: {a: vote.boxes, b: handle.boxes}
  - id: overlay
    type: io.overlay_sink
    params: {path: "${overlay_dir}"}
    inputs: {image: input.left, edges: edges.edges, candidates: vote.candidates,
             boxes: boxes.boxes, doors: handle.doors, stereo: input.stereo}
outputs:
  doors: handle.doors
  handles: handle.handles
  boxes: boxes.boxes
