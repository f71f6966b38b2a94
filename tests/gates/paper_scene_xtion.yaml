# The paper scene through Xtion-like sensors (noise, holes, unsynchronized sensors) with
# the parts stacked (xtion_stacked: noisier in depth than the real sensor, so that the
# truer xtion preset does not pass the method's gates for it), every frame
# (accuracy.paper_scene_xtion_sensors; every 10th in the sanitizer build). The goals set
# for the parts beyond the paper (README.md, "Beyond the paper"): precision 0.97, recall
# 0.93, 35 dB, flicker at most half of what it was without them. Measured, the worse of
# every frame and every 10th: zero-crossing 0.98573 / 0.95289 / 0.99269 / 35.96 dB,
# flicker 0.252 levels (0.199 on every frame); paper 0.98715 / 0.95040 / 0.99182 /
# 35.35 dB. Each threshold keeps the stated margin below that (a quarter of what a
# proportion misses, of the flicker, 0.5 dB), except the paper mode's class-c detection and
# PSNR, which stay at their goals (0.99, 35 dB) with thinner margins (docs/gate_margins.md).
# Scored against the arm-free view in the center sensor's colors, the past image alone is
# the static scene's background up to its noise: on a static scene no gate asks the
# pipeline to beat it; the changing scenes' gates do (changing_scenes.yaml).
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9821, margin: 0.0036}
  - {figure: recall, mode: zero-crossing, min: 0.9411, margin: 0.0118}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9908, margin: 0.0018}
  - {figure: psnr_db, mode: zero-crossing, min: 35.45, margin: 0.5}
  - {figure: flicker.levels, mode: zero-crossing, max: 0.32, margin: 0.063}
  - {figure: precision, mode: paper, min: 0.9839, margin: 0.0032}
  - {figure: recall, mode: paper, min: 0.9379, margin: 0.0124}
  - {figure: class_c_detection, mode: paper, min: 0.99, margin: 0.002}
  - {figure: psnr_db, mode: paper, min: 35, margin: 0.5}
  # Above the baselines by the zero-crossing mode's lead (17.30 dB over homography, 17.02
  # over inpainting, every frame) less 0.5 dB.
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 16.8, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 16.52, margin: 0.5}
