# Door boxes in any photo, 2D only (DRC Atlas poster, section A; docs/image.md):
# image -> working resolution (longer side 640 px) -> histogram equalisation -> bilateral
# filter -> Canny -> line segments (LSD on the filtered image) -> pairs of near-vertical edges with a top edge
# -> `boxes` (class door), and in each door the handle by colour growth (poster D) -> `boxes`
# of class handle -> mapped back into the photo's own pixels.
#   lintel run pipelines/image_doors.yaml --input photo.jpg --output results.jsonl
#   lintel run pipelines/image_doors.yaml --input photos/ --output results.jsonl
#   lintel eval --gt photos/ --pred results.jsonl --metrics boxes     # YOLO labels beside them
#   lintel run pipelines/image_doors.yaml --input photos/ --output r.jsonl --var overlay_dir=out/
#     also draws edges, lines, door pairs and boxes over each photo into out/ (io.overlay_sink)
# --input takes one photo, a folder of photos (JPEG/PNG, any size) or a dataset folder's colour
# camera; every photo writes a results line with `source` naming it and an empty `boxes` list
# when no door is found. Every photo is resized to the working resolution first (image.resize,
# smaller ones enlarged), so each parameter given in pixels below is in working pixels, a fixed
# fraction of the image, and the same photo at any size gives the same boxes; boxes, pairs and
# overlays are mapped back to the photo (image.map_to_input). Nothing here is tuned to a
# particular dataset.
version: 1
name: image_doors
doc: Door boxes from pairs of near-vertical image edges and their top edge, DRC poster 2D stage.
vars:
  working_long_side_px: 640      # the chain's resolution; 0 runs it at each photo's own size
  vertical_tolerance_deg: 10     # a standing robot (or a level hand-held camera) sees doors upright
  min_vertical_length_frac: 0.2  # door edges span a fifth of the image height or more
  min_gap_frac: 0.08             # the two edges of a door are this far apart (fraction of width)
  max_candidates: 3
  hinge_side: unknown            # as seen in the image; unknown searches both sides for the handle
  overlay_dir: ""                # a folder switches the overlay pictures on
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.image_source
nodes:
  - id: work
    type: image.resize
    params:
      long_side_px: ${working_long_side_px}
      upscale: true                # small photos are enlarged: pixel parameters stay fractions
    inputs: {image: input.image, camera: input.camera}
  - id: equalize
    type: image.equalize
    params: {method: clahe, clip_limit: 2.0, tile_grid: 8}
    inputs: {image: work.image}
  - id: smooth
    type: image.bilateral
    params: {diameter_px: 5, sigma_color: 40, sigma_space_px: 3}
    inputs: {image: equalize.image}
  - id: edges
    type: image.canny
    params: {automatic: true}
    inputs: {image: smooth.image}
  - id: lines
    type: image.hough_lines
    params:
      method: lsd                  # local and deterministic segments (docs/image.md)
      vertical_tolerance_deg: ${vertical_tolerance_deg}
      min_vertical_length_frac: ${min_vertical_length_frac}
    inputs: {edges: edges.edges, image: smooth.image}
  - id: pairs
    type: image.door_pairs
    params:
      min_gap_frac: ${min_gap_frac}
      max_candidates: ${max_candidates}
      fuse_iou: 0.6                # each door = the mean of the pairs overlapping it (docs/image.md)
    inputs: {vertical: lines.vertical, horizontal: lines.horizontal, image: work.image}
  - id: handle
    type: image.handle_grow
    params: {hinge_side: "${hinge_side}"}
    inputs: {image: work.image, candidates: pairs.candidates, camera: work.camera}
  - id: boxes
    type: image.merge_boxes
    inputs: {a: pairs.boxes, b: handle.boxes}
  - id: to_input
    type: image.map_to_input
    inputs: {input: input.image, working: work.image, boxes: boxes.boxes,
             candidates: pairs.candidates, segments: lines.segments, edges: edges.edges}
  - id: overlay
    type: io.overlay_sink
    params: {path: "${overlay_dir}"}
    inputs: {image: input.image, edges: to_input.edges, segments: to_input.segments,
             candidates: to_input.candidates, boxes: to_input.boxes}
outputs:
  boxes: to_input.boxes     # the photo's pixels
  handles: handle.handles   # 3D only for a dataset camera (photos have no intrinsics)
