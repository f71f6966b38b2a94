# The paper's rig with its side sensors toed in 10 degrees toward the work area and
# raised 30 mm: not parallel-view; the pipeline serves it rectified (docs/calibration.md,
# "Calibrated rigs").
rig:
  left:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.20, 1.08], rpy_deg: [0, 35, -10]}
  center:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.00, 1.05], rpy_deg: [0, 35, 0]}
  right:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, -0.20, 1.08], rpy_deg: [0, 35, 10]}
