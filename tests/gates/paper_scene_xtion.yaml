# The paper scene through Xtion-like sensors (noise, holes, unsynchronized sensors) with
# the parts stacked (xtion_stacked: noisier in depth than the real sensor, so that the
# truer xtion preset does not pass the method's gates for it), every frame
# (accuracy.paper_scene_xtion_sensors). The gates are
# the goals set for the parts beyond the paper (README.md, "Beyond the paper"): precision
# 0.97, recall 0.93, 35 dB, flicker at most half of what it was without them.
# Scored against the arm-free view in the center sensor's colors, the past image alone is
# the static scene's background up to its noise: on a static scene no gate asks the
# pipeline to beat it; the changing scenes' gates do (changing_scenes.yaml).
gates:
  - {figure: precision, mode: zero-crossing, min: 0.97}
  - {figure: recall, mode: zero-crossing, min: 0.93}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.99}
  - {figure: psnr_db, mode: zero-crossing, min: 35}
  - {figure: flicker.levels, mode: zero-crossing, max: 1.0}
  - {figure: precision, mode: paper, min: 0.97}
  - {figure: recall, mode: paper, min: 0.93}
  - {figure: class_c_detection, mode: paper, min: 0.99}
  - {figure: psnr_db, mode: paper, min: 35}
  - {figure: psnr_db, mode: zero-crossing, beats: homography}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint}
