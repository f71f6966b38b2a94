rig:
  center: {width: 320, height: 240, fx: 285, fy: 285, cx: 159.5, cy: 119.5, pose: {xyz_m: [0, 0, 1], rpy_deg: [0, 30, 0]}, serial: "1208120079"}
  right: {width: 320, height: 240, fx: 285, fy: 285, cx: 159.5, cy: 119.5, distortion: [0.1, -0.2, 0, 0, 0.01], pose: {xyz_m: [0, -0.2, 1], rpy_deg: [0, 30, 0]}, uri: "oni://recording.oni"}
