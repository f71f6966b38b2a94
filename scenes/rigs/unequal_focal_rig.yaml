# The unequal rig (unequal_rig.yaml: side sensors 0.15 m to the left and 0.26 m to the
# right) with a focal length of its own for each camera: 545, 570.3 and 600 px, and the
# right camera's principal point elsewhere again. Parallel-view, but the sides' rows no
# longer meet the center's (the focal lengths differ by 4.4 % and 5.2 %), so it is served
# rectified (tests/gates/rig_unequal_focal.yaml, accuracy.unequal_focal_rig).
rig:
  left:
    width: 640
    height: 480
    fx: 545.0
    fy: 545.0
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
    fx: 600.0
    fy: 600.0
    cx: 325.0
    cy: 240.0
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, -0.26, 1.05], rpy_deg: [0, 35, 0]}
