# The paper scene (scenes/paper_debris.yaml) with perfect sensors, all 271 frames: the
# demo's evaluation (accuracy.paper_scene_perfect_sensors). Each threshold is the value
# measured minus the stated margin (docs/gate_margins.md says how a margin is set: a
# quarter of what a proportion misses, 0.5 dB for a PSNR). Measured with the visibility
# rule, the past view's depth and the steep planes' steps (docs/method.md#zero-crossing-mode):
# zero-crossing 0.999093 / 0.994132 / 0.998555 / 45.10 dB, paper 0.996678 / 0.993585 /
# 0.994622 / 41.28 dB; above homography by 22.37 dB (paper) and 26.19 (zero-crossing),
# above inpainting by 22.23 and 26.05. The zero-crossing recall's gate is the precision
# issue's goal, 0.994, with a thinner margin; the paper mode's recall keeps the gate of the
# round before.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9988, margin: 0.0003}
  - {figure: recall, mode: zero-crossing, min: 0.994, margin: 0.00013}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9982, margin: 0.0004}
  - {figure: psnr_db, mode: zero-crossing, min: 44.6, margin: 0.5}
  - {figure: precision, mode: paper, min: 0.9958, margin: 0.0008}
  - {figure: recall, mode: paper, min: 0.9919, margin: 0.0016}
  - {figure: class_c_detection, mode: paper, min: 0.9932, margin: 0.0013}
  - {figure: psnr_db, mode: paper, min: 40.78, margin: 0.5}
  # Each mode's cover beats the two baselines that use no depth, by what it measured less
  # 0.5 dB: the paper mode by 22.37 dB over homography and 22.23 over inpainting, the
  # zero-crossing mode by 26.19 and 26.05.
  - {figure: psnr_db, mode: paper, beats: homography, by: 21.86, margin: 0.5}
  - {figure: psnr_db, mode: paper, beats: inpaint, by: 21.72, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 25.68, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 25.55, margin: 0.5}
