# The debris-removal orbit of the paper (Sugimoto et al., Fig. 8): the S, L and U joints
# (theta1..theta3) move, R, B and T stay fixed. The arm starts at rest, upright and swung
# 60 degrees to the right, swings over the debris 0.38 m in front of its base, goes down to
# it (the paper's input images are taken at t = 4.5 s), holds, lifts and returns.
# With B at -45 degrees the gripper points straight down when L - U = 50 degrees... at
# the bottom of the motion (L = 50, U = 0) the flange is about 0.19 m above the floor and
# the fingertips reach the top of a 100 mm block.
# Angles in degrees, in the order of `joints`; see README.md, "Orbit file".
orbit:
  rate_hz: 30
  joints: [joint_s, joint_l, joint_u, joint_r, joint_b, joint_t]
  keyframes:
    - {t_s: 0.0, q_deg: [-60, 0, 0, 0, -45, 0]}
    - {t_s: 2.5, q_deg: [0, 25, 15, 0, -45, 0]}
    - {t_s: 4.5, q_deg: [0, 50, 0, 0, -45, 0]}
    - {t_s: 5.5, q_deg: [0, 50, 0, 0, -45, 0]}
    - {t_s: 7.5, q_deg: [0, 25, 15, 0, -45, 0]}
    - {t_s: 9.0, q_deg: [-60, 0, 0, 0, -45, 0]}
