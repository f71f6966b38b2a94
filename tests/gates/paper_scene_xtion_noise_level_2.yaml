# Twice the xtion_stacked model's random parts (accuracy.paper_scene_xtion_noise_level_2): the side
# depths' smoothing, gaps and shadows (pipeline/method/include/halfdr/method/side_depth.h) keep
# the recall, which falls to 0.63 without them. Measured every 10th frame: 0.97087 /
# 0.93229 / 33.21 dB; every 30th (the sanitizer build's sample): 0.96982 / 0.93143 /
# 33.09 dB. The thresholds keep the stated margins (a quarter of what a proportion
# misses, 0.5 dB) below the worse of the two.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9622, margin: 0.0075}
  - {figure: recall, mode: zero-crossing, min: 0.9142, margin: 0.0171}
  - {figure: psnr_db, mode: zero-crossing, min: 32.59, margin: 0.5}
