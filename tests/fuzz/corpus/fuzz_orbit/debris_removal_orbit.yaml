# The debris-removal orbit of the paper (Sugimoto et al., Fig. 8): the S, L and U joints
# (theta1..theta3) move, R, B and T stay fixed. The arm starts at rest, upright and swung
# 60 degrees to the right, swings over the debris in front of its base, goes down to it
# (the paper's input images are taken at t = 4.5 s), holds, lifts and returns.
# The gripper's pitch below the horizontal is L - U + 45 degrees with B at -45. At the
# bottom of the motion (L = 26, U = -12, pitch 83 degrees) the flange is at x = 0.34 m,
# 0.30 m above the floor, and the fingertips reach down to 0.20 m: the top of two
# 100 mm blocks stacked, as scenes/paper_debris.yaml has them in front of the robot.
# Angles in degrees, in the order of `joints`; see README.md, "Orbit file".
orbit:
  rate_hz: 30
  joints: [joint_s, joint_l, joint_u, joint_r, joint_b, joint_t]
  keyframes:
    - {t_s: 0.0, q_deg: [-60, 0, 0, 0, -45, 0]}
    - {t_s: 2.5, q_deg: [0, 10, 5, 0, -45, 0]}
    - {t_s: 4.5, q_deg: [0, 26, -12, 0, -45, 0]}
    - {t_s: 5.5, q_deg: [0, 26, -12, 0, -45, 0]}
    - {t_s: 7.5, q_deg: [0, 10, 5, 0, -45, 0]}
    - {t_s: 9.0, q_deg: [-60, 0, 0, 0, -45, 0]}
