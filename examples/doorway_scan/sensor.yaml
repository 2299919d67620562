# Written by apps/example_data (see examples/README.md).
format: lintel-dataset
version: 1
description: simulated tilting-laser scan of a room corner with an open doorway and a closed door
sensors:
  cloud:
    frame: laser
    T_base_sensor: {xyz: [0, 0, 1.2], rpy_deg: [0, 0, 0]}
