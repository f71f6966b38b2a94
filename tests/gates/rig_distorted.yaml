# The paper scene, every frame, zero-crossing mode, on the rig with lens distortion, served rectified (accuracy.distorted_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99763 / 0.99014 / 0.99758, 37.40 dB, 19.28 dB over homography, 18.36 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.997, margin: 0.00059}
  - {figure: recall, mode: zero-crossing, min: 0.989, margin: 0.0025}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9969, margin: 0.00061}
  - {figure: psnr_db, mode: zero-crossing, min: 36.90, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 18.78, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 17.86, margin: 0.5}
