# The paper scene (scenes/paper_debris.yaml) with perfect sensors, all 271 frames: the
# demo's evaluation (accuracy.paper_scene_perfect_sensors). Each threshold is the value
# measured minus the stated margin (docs/gate_margins.md says how a margin is set: a
# quarter of what a proportion misses, 0.5 dB for a PSNR), except where the validation
# issue's goal is higher: zero-crossing precision stays at its goal 0.995 (measured
# 0.99555, so its margin is thinner than stated). Measured: zero-crossing 0.99555 /
# 0.99398 / 0.99198 / 40.76 dB, paper 0.99376 / 0.99359 / 0.98865 / 39.52 dB; above
# homography by 20.61 dB (paper) and 21.85 (zero-crossing), above inpainting by 20.47 and 21.71.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.995, margin: 0.0011}
  - {figure: recall, mode: zero-crossing, min: 0.9924, margin: 0.0015}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9899, margin: 0.002}
  - {figure: psnr_db, mode: zero-crossing, min: 40.26, margin: 0.5}
  - {figure: precision, mode: paper, min: 0.9921, margin: 0.0016}
  - {figure: recall, mode: paper, min: 0.9919, margin: 0.0016}
  - {figure: class_c_detection, mode: paper, min: 0.9858, margin: 0.0028}
  - {figure: psnr_db, mode: paper, min: 39.02, margin: 0.5}
  # Both modes' covers beat the two baselines that use no depth, by what they measured
  # (the paper mode's, the smaller) less 0.5 dB.
  - {figure: psnr_db, beats: homography, by: 20.1, margin: 0.5}
  - {figure: psnr_db, beats: inpaint, by: 19.96, margin: 0.5}
