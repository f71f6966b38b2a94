# The paper scene, every frame, zero-crossing mode, on the misaligned rig, served rectified (accuracy.misaligned_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99608 / 0.99015 / 0.99438, 39.49 dB, 20.59 dB over homography, 20.43 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9951, margin: 0.00098}
  - {figure: recall, mode: zero-crossing, min: 0.989, margin: 0.0025}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9929, margin: 0.0014}
  - {figure: psnr_db, mode: zero-crossing, min: 38.98, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 20.08, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 19.93, margin: 0.5}
