# The paper scene, every frame, zero-crossing mode, on rigs the pipeline serves rectified
# (scenes/rigs: misaligned, toed in, distorted), on a parallel rig with unequal baselines
# and off-center principal points (unequal: 0.9988 / 0.9944 / 0.9984, 44.8 dB, 24.8 dB over
# homography, 25.9 over inpainting) and on the paper rig's calibration (accuracy.*_rig,
# accuracy.calibrated_rig; docs/method.md#calibrated-rigs). The goals: at
# least 0.99 / 0.985 / 0.95, and no figure more than 0.005 below the ideal rig's on the
# same frames (0.9956, 0.9940, 0.9920 on all 271 frames): so 0.9906, 0.9890, 0.9870.
# Measured (worst of the four rigs): 0.99121 (toed in), 0.98996 (distorted), 0.98718 (toed
# in): each goal is above the worst value minus the stated margin (a quarter of what it
# misses), so the thresholds are the goals and those margins are thinner than stated
# (docs/gate_margins.md). The covers: at least the worst rig's PSNR (36.05 dB, distorted)
# less 0.5 dB, and above the baselines by the worst rig's lead (17.93 dB over homography,
# 17.01 over inpainting, both distorted) less 0.5 dB.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9906, margin: 0.0022}
  - {figure: recall, mode: zero-crossing, min: 0.989, margin: 0.0025}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.987, margin: 0.0032}
  - {figure: psnr_db, mode: zero-crossing, min: 35.54, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 17.43, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 16.5, margin: 0.5}
