# A block falls from the pile after the past image was taken (the physics runs through
# the sequence, and the arm pushes what it touches).
scene:
  name: block_falls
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
  # Three blocks on the floor (none inside another: scene check refuses that), and a fourth
  # left above the first,
  # 4 cm above it and more than half of it overhanging: it drops onto the edge and
  # topples off the pile once the sequence starts.
  debris:
    size_m: [0.2, 0.2, 0.1]
    mass_kg: 2.0
    material: debris
    poses:
      - {xyz_m: [0.333, 0.028, 0.050], rpy_deg: [0, 0, -24.1]}
      - {xyz_m: [0.367, -0.258, 0.050], rpy_deg: [0, 0, 18.1]}
      - {xyz_m: [0.585, 0.000, 0.050], rpy_deg: [0, 0, 10.0]}
      - {xyz_m: [0.390, 0.156, 0.190], rpy_deg: [0, 0, -24.1]}
  lights:
    - {direction: [0.4, -0.3, -1.0], intensity: 0.6}
    - {direction: [-0.6, 0.5, -0.4], intensity: 0.25}
  ambient: 0.3
  shadows: false
  physics: {arm: push}
  sensor: {model: perfect}
