# Hand-eye calibration of the simulated eye-in-hand dataset. Make it first:
#   ./build/lintel sim sim/scenarios/calibration_tag_board_eye_in_hand.yaml --out /tmp/calib
# then:
#   ./build/lintel calibrate examples/calibration/sim_eye_in_hand.yaml
# and compare T_ee_camera in /tmp/calib/calibration.yaml with groundtruth.json `arm`.
board: board_5x7_tag36h11.yaml     # relative to this file
dataset: /tmp/calib                # sensor.yaml (intrinsics), color/ images, robot_poses.csv
camera: color
mode: eye_in_hand
output: /tmp/calib/calibration.yaml
detector: {decimation: 1.0, blur: 0.0, threads: 1, refine_edges: true, border_margin_px: 4}
solver:
  initial_method: best             # or tsai, park, horaud, andreff, daniilidis
  refine_intrinsics: false
  robot_rotation_sigma_deg: 0.05   # the arm's pose repeatability (per axis)
  robot_translation_sigma_mm: 0.5
  pixel_sigma: 0                   # 0: estimated from the residuals
  loss: huber                      # none, huber, cauchy
  loss_scale_px: 2.0
  outlier_view_factor: 3.0
  drop_outlier_views: false
