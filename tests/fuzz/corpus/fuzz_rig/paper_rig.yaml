# The paper's rig (Sugimoto et al., section IV-A): three ASUS Xtion Pro Live sensors side by
# side, left and right 200 mm from the center, all with the same orientation, 640x480.
# fx = fy = 570.3 px is the usual Kinect v1 / Xtion figure at 640x480 (about 58 x 45 deg
# field of view); the principal point is the image center (pixel centers at integers).
#
# World frame: the robot's base frame on the floor (REP-103: x forward, y left, z up).
# The sensors look over the robot's shoulder: 0.55 m behind its S axis, 1.05 m above the
# floor, pitched down 35 degrees, so that the work area 0.3-0.5 m in front of the robot is
# 1.25-1.5 m from them, beyond the Xtion's 0.8 m minimum range. The paper's figure defines
# another world frame; scenes/paper_debris.yaml says how its numbers map onto this one.
#
# pose is the sensor body (x along the optical axis, y left, z up); see docs/formats.md, "Rig file".
rig:
  left:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    distortion: [0, 0, 0, 0, 0]
    pose: {xyz_m: [-0.55, 0.20, 1.05], rpy_deg: [0, 35, 0]}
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
    pose: {xyz_m: [-0.55, -0.20, 1.05], rpy_deg: [0, 35, 0]}
