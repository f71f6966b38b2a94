# The paper scene, every frame, zero-crossing mode, on the unequal rig with a focal length
# of its own for each camera, served rectified (accuracy.unequal_focal_rig;
# docs/method.md#calibrated-rigs). The calibrated-rigs goals stay the floor: precision,
# recall and class-c detection at least 0.9906, 0.9890 and 0.9870 (0.99 / 0.985 / 0.95, and
# no figure more than 0.005 below the ideal rig's on the same frames). Above them, each
# threshold is this rig's measured value less the stated margin (a quarter of what a
# proportion misses, 0.5 dB), rounded away from the value (docs/gate_margins.md).
# Measured: 0.99654 / 0.99035 / 0.99587, 37.54 dB, 19.85 dB over homography, 18.60 over inpainting.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9956, margin: 0.00086}
  - {figure: recall, mode: zero-crossing, min: 0.989, margin: 0.0024}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9948, margin: 0.001}
  - {figure: psnr_db, mode: zero-crossing, min: 37.04, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 19.35, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 18.09, margin: 0.5}
