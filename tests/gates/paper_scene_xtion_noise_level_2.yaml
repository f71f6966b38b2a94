# Twice the xtion_stacked model's random parts (accuracy.paper_scene_xtion_noise_level_2): the side
# depths' smoothing, gaps and shadows (pipeline/include/halfdr/method/side_depth.h) keep
# the recall, which falls to 0.63 without them.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.95}
  - {figure: recall, mode: zero-crossing, min: 0.80}
  - {figure: psnr_db, mode: zero-crossing, min: 32}
