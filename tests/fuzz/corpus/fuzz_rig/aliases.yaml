rig:
  left:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: &d [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.20, 1.05], rpy_deg: [0, 35, 0]}
  center:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: *d
    pose: {xyz_m: [-0.55, 0.00, 1.05], rpy_deg: [0, 35, 0]}
  right:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: *d
    pose: {xyz_m: [-0.55, -0.20, 1.05], rpy_deg: [0, 35, 0]}
