# The paper scene with a lamp hanging between the center sensor and the work area: a box
# that stands in front of the arm in the center view for part of the orbit. The pipeline
# must keep that foreground as it is where the arm model lies behind it
# (docs/pipeline.md, "Something in front of the arm").
scene:
  name: lamp_in_front
  seed: 21
  rig: rigs/paper_rig.yaml
  robot:
    urdf: ../robots/hp3j/hp3j.urdf
    base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    orbit: ../robots/hp3j/debris_removal_orbit.yaml
    material: motoman_blue
  materials:
    motoman_blue: {rgb: [0.10, 0.25, 0.60]}
    brick_picture: {texture: textures/brick_wall.png}
    concrete: {rgb: [0.45, 0.45, 0.43]}
    debris: {rgb: [0.70, 0.66, 0.58]}
  floor: {material: concrete, half_size_m: 3.0}
  bodies:
    # The lamp: 0.45 m in front of the sensors (nearer than an Xtion measures), on the center sensor's line of sight to the
    # gripper over the debris.
    - name: lamp
      box_m: [0.08, 0.08, 0.08]
      pose: {xyz_m: [-0.20, 0.0, 0.755]}
      material: debris
    # The board stands upright behind the debris, its picture facing the robot; its
    # front face is at x = 0.70 m.
    - name: board
      box_m: [0.02, 1.0, 0.8]
      pose: {xyz_m: [0.71, 0, 0.4]}
      material: brick_picture
  # Four blocks as they settled when dropped one after another onto the floor: three lie on
  # the floor and one on top of another straight in front of the robot, where the orbit's
  # gripper comes down on the pile. The poses are written out (to 0.01 mm and 0.0001 deg)
  # rather than drawn, so that this scene, which every figure of the README is measured on,
  # stays the same whatever the random generator; `scatter:` (as in scenes/changing/)
  # drops blocks instead.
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
  sensor: {model: perfect}
