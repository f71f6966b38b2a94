# The paper scene, every frame, zero-crossing mode, on the paper rig as halfdr calibrate estimates it, on images of the true rig (accuracy.calibrated_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99808 / 0.99175 / 0.99905, 38.63 dB, 19.72 dB over homography, 19.58 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9975, margin: 0.00048}
  - {figure: recall, mode: zero-crossing, min: 0.9896, margin: 0.0021}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9988, margin: 0.00024}
  - {figure: psnr_db, mode: zero-crossing, min: 38.13, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 19.21, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 19.08, margin: 0.5}
