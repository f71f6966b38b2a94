# The paper's rig with its side sensors at unequal distances from the center (0.15 m to the
# left, 0.26 m to the right) and every principal point off the image center by the same
# (11.5, 6.5) px: still parallel-view, served as it is, and each side's disparities are its
# own baseline's (tests/gates/rig_unequal.yaml, accuracy.unequal_rig).
rig:
  left:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 331.0
    cy: 246.0
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.15, 1.05], rpy_deg: [0, 35, 0]}
  center:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 331.0
    cy: 246.0
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.00, 1.05], rpy_deg: [0, 35, 0]}
  right:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 331.0
    cy: 246.0
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, -0.26, 1.05], rpy_deg: [0, 35, 0]}
