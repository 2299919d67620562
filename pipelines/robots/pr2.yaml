# Willow Garage PR2 (Rusu et al. 2009, section III): a Hokuyo UTM-30 on a tilt stage above
# the base, sweeping up and down in front of the robot; point clouds with intensity.
#   lintel run --robot pr2 --input scan.pcd --output results.jsonl
robot: pr2
doc: PR2 tilting Hokuyo UTM-30 at 1.2 m, level, facing forward; h_min 1.5 m.
pipeline: ../pr2_tilting_laser.yaml
sensors:
  tilting_laser: {xyz: [0.0, 0.0, 1.2], rpy_deg: [0, 0, 0]}
vars:
  min_height_m: 1.5
set:
  handles.min_handle_points: 5
