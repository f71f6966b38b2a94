# The paper scene, every frame, zero-crossing mode, on the toed-in rig, served rectified (accuracy.toed_in_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99703 / 0.99059 / 0.99551, 40.57 dB, 23.97 dB over homography, 21.52 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9962, margin: 0.00074}
  - {figure: recall, mode: zero-crossing, min: 0.989, margin: 0.0024}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9943, margin: 0.0011}
  - {figure: psnr_db, mode: zero-crossing, min: 40.07, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 23.47, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 21.02, margin: 0.5}
