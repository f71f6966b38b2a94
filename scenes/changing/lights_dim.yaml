# The paper scene whose light drops to 60 % at 3 s, after the past image was taken: the
# past image is too bright everywhere from then on, while the side sensors see the change.
scene:
  name: lights_dim
  seed: 21
  rig: halfdr://scenes/rigs/paper_rig.yaml
  robot:
    urdf: halfdr://robots/hp3j/hp3j.urdf
    base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    orbit: halfdr://robots/hp3j/debris_removal_orbit.yaml
    material: motoman_blue
  materials:
    motoman_blue: {rgb: [0.10, 0.25, 0.60]}
    brick_picture: {texture: halfdr://scenes/textures/brick_wall.png}
    concrete: {rgb: [0.45, 0.45, 0.43]}
    debris: {rgb: [0.70, 0.66, 0.58]}
  floor: {material: concrete, half_size_m: 3.0}
  bodies:
    # The board stands upright behind the debris, its picture facing the robot; its
    # front face is at x = 0.70 m.
    - name: board
      box_m: [0.02, 1.0, 0.8]
      pose: {xyz_m: [0.71, 0, 0.4]}
      material: brick_picture
  # The debris of scenes/paper_debris.yaml, where it settled: three blocks on the floor
  # and one on top of another straight in front of the robot.
  debris:
    size_m: [0.2, 0.2, 0.1]
    mass_kg: 2.0
    material: debris
    poses:
      - {xyz_m: [0.33271, 0.02797, 0.05], rpy_deg: [0, 0, -24.0634]}
      - {xyz_m: [0.36708, -0.25834, 0.05], rpy_deg: [0, 0, 18.1214]}
      - {xyz_m: [0.45603, 0.19371, 0.05], rpy_deg: [0, 0, -113.9647]}
      - {xyz_m: [0.35029, 0.02342, 0.15], rpy_deg: [0, 0, 95.2142]}
  lights:
    - {direction: [0.4, -0.3, -1.0], intensity: 0.6}
    - {direction: [-0.6, 0.5, -0.4], intensity: 0.25}
  ambient: 0.3
  shadows: false
  lighting_change: {at_s: 3.0, scale: 0.6}
  sensor: {model: perfect}
