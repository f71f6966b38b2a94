orbit: {rate_hz: 1000, joints: [a, b], keyframes: [{t_s: 0, q_deg: [0, 1]}, {t_s: 0.001, q_deg: [1e-3, -2]}, {t_s: 0.5, q_deg: [0, 3]}]}
