# learn/handle_data.py v1, split test, seed 2, scene 3
name: handle_test_00003
description: 'learn/handle_data.py v1 test: knob handle, lidar depth, 9 of 10 frames aimed at it'
frames: 10
rate_hz: 1
materials:
  wall:
    color: [0.2827, 0.2801, 0.3111]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: noise
  leaf:
    color: [0.0841, 0.0938, 0.0876]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: noise
  casing:
    color: [0.1593, 0.0939, 0.0486]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: none
  floor_main:
    color: [0.0456, 0.1324, 0.0629]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
  handle:
    color: [0.1316, 0.0692, 0.0274]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: none
  clutter0:
    color: [0.0434, 0.1284, 0.4092]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: wood
  clutter1:
    color: [0.2841, 0.1543, 0.1765]
    reflectivity: 0.5
    specular: false
    glass: false
    texture: noise
scene:
  floor: {material: floor_main}
  light:
    direction: [-0.7114, -0.2087, -0.671]
    ambient: 0.487
    diffuse: 0.766
  walls:
  - id: front
    start: [-3.6706, 0.0]
    end: [3.6706, 0.0]
    height: 2.691
    thickness: 0.176
    material: wall
    openings:
    - id: doorway0
      kind: doorway
      offset: 3.291
      width: 0.904
      height: 2.0
      door:
        id: door0
        hinge: left
        swing: push
        angle_deg: 19.26
        thickness: 0.045
        inset: 0.001
        material: leaf
        handle: {type: knob, height: 1.06, diameter: 0.0658, standoff: 0.0804, rose_diameter: 0.043, edge_offset: 0.06,
          faces: front, material: handle}
      casing: {width: 0.089, depth: 0.017, material: casing}
  - id: back
    start: [-3.6706, -2.9334]
    end: [3.6706, -2.9334]
    height: 2.691
    material: wall
  - id: left
    start: [-3.6706, 5.0]
    end: [-3.6706, -2.9334]
    height: 2.691
    material: wall
  - id: right
    start: [3.6706, -2.9334]
    end: [3.6706, 5.0]
    height: 2.691
    material: wall
  boxes:
  - id: box0
    center: [-0.9143, 1.4037, 0.6157]
    size: [0.5982, 0.3266, 1.2314]
    yaw_deg: -8.2
    material: clutter0
  - id: box1
    center: [-0.7389, 1.2146, 0.6133]
    size: [0.5449, 0.5647, 1.2266]
    yaw_deg: -1.4
    material: clutter1
sensors:
  color:
    mount: &id001
      xyz: [0, 0, 0]
      rpy_deg: [0, 0, 0]
    intrinsics: {width: 448, height: 448, fx: 399.05, fy: 399.05, cx: 220.0, cy: 223.05}
    noise_sigma: 0.0068
  depth:
    model: lidar
    mount: *id001
    intrinsics: {width: 224, height: 224, fx: 199.525, fy: 199.525, cx: 109.75, cy: 111.275}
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
  - xyz: [-0.0241, 1.4742, 1.6903]
    rpy_deg: [-101.2958, 10.3253, 166.6111]
  - xyz: [-0.7669, 0.2722, 0.8748]
    rpy_deg: [-59.5741, -1.6378, -136.9196]
  - xyz: [-0.3968, 0.2086, 1.101]
    rpy_deg: [-86.7541, -2.3459, -148.0358]
  - xyz: [-0.3198, 0.4209, 0.9468]
    rpy_deg: [-74.1763, -2.7284, 169.3932]
  - xyz: [-0.4425, 0.6077, 1.6027]
    rpy_deg: [-128.8735, 2.1783, 109.8159]
  - xyz: [-0.3402, 0.7555, 1.7638]
    rpy_deg: [-134.7485, 2.2089, 158.0898]
  - xyz: [-0.3381, 0.3471, 0.9851]
    rpy_deg: [-97.9209, -1.0038, 166.3186]
  - xyz: [0.3558, 0.7603, 1.2555]
    rpy_deg: [-89.4409, -7.7575, 133.5678]
  - xyz: [-0.4919, 0.6654, 0.8765]
    rpy_deg: [-59.4004, -4.7289, -155.8022]
  - xyz: [-0.3162, 0.4056, 1.3364]
    rpy_deg: [-122.7243, -5.0113, -152.4156]
