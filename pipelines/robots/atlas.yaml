# Boston Dynamics Atlas with a Carnegie Robotics Multisense head (DRC stereo door poster,
# Fig. 1a): a rectified stereo pair about 1 m up in the simulated scenarios (stereo_*), level,
# facing forward; the 7 cm Multisense SL baseline is replaced by the 12 cm of the scenarios.
# The pose is the left (reference) camera's optical frame in the base frame, as in the
# stereo_* scenarios (0.06 m left of the base centre):
#   lintel run --robot atlas --input stereo_dataset --output results.jsonl
robot: atlas
doc: Atlas stereo head, 1 m up, level, facing forward; 0.8-1.0 m doors, 10-frame vote.
pipeline: ../atlas_stereo.yaml
sensors:
  left: {xyz: [0.0, 0.06, 1.0], rpy_deg: [-90, 0, -90]}
vars:
  min_width_m: 0.8
  max_width_m: 1.0
  window: 10
  min_votes: 5
set: {}
