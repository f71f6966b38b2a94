# The paper scene, every frame, zero-crossing mode, on rigs the pipeline serves rectified
# (scenes/rigs: misaligned, toed in, distorted) and on the paper rig's calibration
# (accuracy.*_rig, accuracy.calibrated_rig; docs/method.md#calibrated-rigs). The goals: at
# least 0.99 / 0.985 / 0.95, and no figure more than 0.005 below the ideal rig's on the
# same frames (0.9956, 0.9940, 0.9920 on all 271 frames): so 0.9906, 0.9890, 0.9870.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9906}
  - {figure: recall, mode: zero-crossing, min: 0.989}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.987}
  - {figure: psnr_db, mode: zero-crossing, beats: homography}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint}
