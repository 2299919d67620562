version: 1
name: handle_cnn_rgbd
doc: >
  Door handles in 3D from an RGB-D dataset with lintel's handle heat-map network
  (learn/handle_net.py, docs/learn.md "Handle heat-map network"; the paper's MobileIsometryDet):
  colour + registered depth as a 4-plane input, run by OpenCV DNN in detect.handle_heatmap,
  which takes the peak of the centre-probability map, the depth of the handle's front surface
  around it (depth_from front) and the intrinsics (eq. 1) for the position, and the quaternion
  channels for the orientation and the side a lever's free end points to.
  The shipped model (models/handle_net.onnx, docs/handle_model_card.md) is trained on
  simulated RGB-D only and needs the depth: on photos without depth it fires anywhere. Retrain
  with scripts/train_handle_net.sh, or give another with --var model=FILE.onnx. Handles are in
  the base frame (position = grasp point, axis = lever direction from the quaternion, side,
  score);
  cameras on an arm (sensor.yaml mount: arm) are followed frame by frame.
vars:
  model: ${pipeline_dir}/../models/handle_net.onnx
  min_score: 0.5
  max_handles: 1
max_in_flight: 4
source:
  id: input
  type: io.rgbd_source
nodes:
  - id: handle_net
    type: detect.handle_heatmap
    params:
      model: ${model}
      input_size: [448, 448]
      resize: stretch              # learn/handle_data.py stretches each frame to 448 x 448
      swap_rb: true
      input_channels: rgbd
      depth_max_m: 8.0             # learn/handle_net.py DEPTH_MAX_M
      activation: none             # channel 0 is a sigmoid output
      quaternion_order: xyzw
      min_score: ${min_score}
      max_handles: ${max_handles}
    inputs: {image: input.color, depth: input.depth, camera: input.camera}
outputs:
  handles: handle_net.handles
  boxes: handle_net.boxes
