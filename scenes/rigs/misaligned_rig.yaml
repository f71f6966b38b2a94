# The paper's rig with calibration-sized errors: the left sensor yawed 0.6 degrees and the
# right one rolled 0.4 degrees (halfdr rig check: rows off by several pixels). The
# pipeline serves it rectified (docs/calibration.md, "Calibrated rigs").
rig:
  left:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.20, 1.05], rpy_deg: [0, 35, 0.6]}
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
    pose: {xyz_m: [-0.55, -0.20, 1.05], rpy_deg: [0.4, 35, 0]}
