# The paper's experiment (Sugimoto et al., section IV): a board of 1000 x 800 mm carrying a
# picture of a brick wall, cuboid debris of 200 x 200 x 100 mm scattered in front of it,
# the MOTOMAN-HP3J on its debris-removal orbit, three Xtion-class sensors 200 mm apart.
#
# How the paper's numbers map: the paper's world frame (its Fig. 7(a), which we do not
# have) puts the center camera at Z = 150 mm and Y = 250 mm and the side cameras at
# X = +-200 mm from it. Here the world is the robot's base frame on the floor (REP-103),
# the paper's X (the baseline) is our y, and only the 200 mm baselines are kept: the
# sensors stand 0.55 m behind and 1.05 m above the robot's base (rigs/paper_rig.yaml), so
# that the debris, 0.3-0.5 m in front of the base and within the arm's 532 mm reach, is
# 1.25-1.5 m from them (beyond the Xtion's 0.8 m minimum range), and the arm passes
# between the sensors and the debris while it works.
scene:
  name: paper_debris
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
