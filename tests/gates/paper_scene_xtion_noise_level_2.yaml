# Twice the xtion_stacked model's random parts (accuracy.paper_scene_xtion_noise_level_2): the side
# depths' smoothing, gaps and shadows (pipeline/method/include/halfdr/method/side_depth.h) keep
# the recall, which falls to 0.63 without them. Measured every 10th frame: 0.97698 /
# 0.92436 / 34.00 dB; every 30th (the sanitizer build's sample): 0.97570 / 0.92266 /
# 34.01 dB. Precision and PSNR keep the stated margins (a quarter of what a proportion
# misses, 0.5 dB) below the worse of the two. The recall's threshold was set when it
# measured 0.93143 (every 30th frame); it has fallen 0.0088 since, and the threshold stays
# where it was, its margin thinner than stated.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9696, margin: 0.006}
  - {figure: recall, mode: zero-crossing, min: 0.9142, margin: 0.0171}
  - {figure: psnr_db, mode: zero-crossing, min: 33.49, margin: 0.5}
