# learn/handle_data.py v1, split test, seed 2, scene 0
name: handle_test_00000
description: 'learn/handle_data.py v1 test: lever handle, kinect depth, 9 of 10 frames aimed at it'
frames: 10
rate_hz: 1
materials:
  wall:
    color: [0.2938, 0.2689, 0.2934]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: none
  leaf:
    color: [0.1743, 0.0951, 0.0505]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
  casing:
    color: [0.199, 0.1086, 0.0461]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: none
  floor_main:
    color: [0.0545, 0.0445, 0.0601]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
  handle:
    color: [0.0729, 0.0422, 0.0205]
    reflectivity: 0.5
    specular: true
    glass: false
    texture: none
  clutter0:
    color: [0.2255, 0.39, 0.1568]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
  clutter1:
    color: [0.5118, 0.672, 0.1051]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: none
  clutter2:
    color: [0.1366, 0.211, 0.2559]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
scene:
  floor: {material: floor_main}
  light:
    direction: [-0.0747, -0.4433, -0.8933]
    ambient: 0.274
    diffuse: 0.816
  walls:
  - id: front
    start: [-3.1216, 0.0]
    end: [3.1216, 0.0]
    height: 2.476
    thickness: 0.187
    material: wall
    openings:
    - {id: opening1, offset: 1.823, width: 0.786, kind: doorway}
    - id: doorway0
      kind: doorway
      offset: 3.022
      width: 0.803
      height: 2.013
      door:
        id: door0
        hinge: left
        swing: push
        angle_deg: 0.0
        thickness: 0.04
        inset: 0.012
        material: leaf
        handle: {type: lever, height: 1.184, diameter: 0.0214, standoff: 0.0635, rose_diameter: 0.051,
          edge_offset: 0.078, faces: front, length: 0.1149, material: handle}
      casing: {width: 0.084, depth: 0.015, material: casing}
  - id: back
    start: [-3.1216, -3.8339]
    end: [3.1216, -3.8339]
    height: 2.476
    material: wall
  - id: left
    start: [-3.1216, 5.0]
    end: [-3.1216, -3.8339]
    height: 2.476
    material: wall
  - id: right
    start: [3.1216, -3.8339]
    end: [3.1216, 5.0]
    height: 2.476
    material: wall
  boxes:
  - id: box0
    center: [-0.3793, 1.0816, 0.4537]
    size: [0.2248, 0.4983, 0.9074]
    yaw_deg: 5.9
    material: clutter0
  - id: box1
    center: [0.7175, 0.8361, 0.3487]
    size: [0.61, 0.4709, 0.6974]
    yaw_deg: 16.1
    material: clutter1
  - id: box2
    center: [-1.4633, 1.1911, 0.5413]
    size: [0.6501, 0.5579, 1.0827]
    yaw_deg: 7.7
    material: clutter2
  occluders:
  - id: passer_by
    radius: 0.22
    height: 1.75
    waypoints:
    - [-2.4639, 1.0587]
    - [2.5361, 1.0587]
    speed: 0.7143934473406202
    start_time: 0
    loop: true
    material: person
sensors:
  color:
    mount: &id001
      xyz: [0, 0, 0]
      rpy_deg: [0, 0, 0]
    intrinsics: &id002 {width: 448, height: 448, fx: 342.76, fy: 342.76, cx: 219.67, cy: 220.72}
    noise_sigma: 0.015
  depth:
    model: kinect
    mount: *id001
    intrinsics: *id002
  laser:
    mount:
      xyz: [0, 0, 0.3]
      rpy_deg: [0, 0, 0]
    fov_deg: 1
    step_deg: 1
    tilt_min_deg: 0
    tilt_max_deg: 0
main_sensor: color
trajectory:
  type: static
  pose: [0, 0, 0]
odometry: {x_sigma_per_sqrt_m: 0, y_sigma_per_sqrt_m: 0, yaw_sigma_deg_per_sqrt_m: 0}
arm:
  sensors: [color, depth]
  poses:
  - xyz: [-0.009, 0.9332, 1.7235]
    rpy_deg: [-107.2809, -3.3424, -168.3176]
  - xyz: [0.2965, 0.34, 1.0685]
    rpy_deg: [-75.9228, 0.5159, 142.978]
  - xyz: [0.2593, 0.6332, 1.0166]
    rpy_deg: [-90.8421, -0.2389, 168.6554]
  - xyz: [1.0852, 1.1903, 1.8461]
    rpy_deg: [-132.2338, -3.84, 148.7443]
  - xyz: [-0.4472, 0.4685, 1.395]
    rpy_deg: [-122.317, -3.0881, -113.7779]
  - xyz: [0.4325, 0.4658, 1.0814]
    rpy_deg: [-84.2084, -8.7284, 159.6904]
  - xyz: [-0.2272, 0.3197, 1.0728]
    rpy_deg: [-59.1442, 2.6346, -147.3151]
  - xyz: [0.2998, 0.4498, 1.4539]
    rpy_deg: [-144.6667, 7.156, 154.0263]
  - xyz: [-0.0566, 0.4826, 1.1889]
    rpy_deg: [-67.1157, 2.7851, 99.2798]
  - xyz: [-0.1472, 0.3855, 1.129]
    rpy_deg: [-100.4868, -3.0149, -119.3783]
