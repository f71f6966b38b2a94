orbit:
  rate_hz: 15
  joints: [joint_s]
  keyframes:
    - {t_s: -1, q_deg: [10]}
