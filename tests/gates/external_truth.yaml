# The paper scene, every 10th frame, scored through the external-dataset path: the true
# classes recomputed by reprojection from the dataset's arm masks and arm-free images
# (accuracy.external_truth_agrees_with_simulator). That the two scorings agree does not
# show that the pipeline works, for both score the same output: these gates do, on the
# recomputed scoring, at its measured values less the stated margins (a quarter of what a
# proportion misses, 0.5 dB). Measured: zero-crossing 0.99971 / 0.99533, 45.61 dB; paper
# 0.99782 / 0.99519, 41.35 dB.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9996, margin: 0.00007}
  - {figure: recall, mode: zero-crossing, min: 0.9941, margin: 0.0011}
  - {figure: psnr_db, mode: zero-crossing, min: 45.1, margin: 0.5}
  - {figure: precision, mode: paper, min: 0.9972, margin: 0.00054}
  - {figure: recall, mode: paper, min: 0.9939, margin: 0.0012}
  - {figure: psnr_db, mode: paper, min: 40.85, margin: 0.5}
