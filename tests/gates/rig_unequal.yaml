# The paper scene, every frame, zero-crossing mode, on the parallel rig with unequal baselines and off-center principal points (accuracy.unequal_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99877 / 0.99443 / 0.99836, 44.84 dB, 24.86 dB over homography, 25.89 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9984, margin: 0.00031}
  - {figure: recall, mode: zero-crossing, min: 0.993, margin: 0.0014}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9979, margin: 0.00041}
  - {figure: psnr_db, mode: zero-crossing, min: 44.33, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 24.36, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 25.39, margin: 0.5}
