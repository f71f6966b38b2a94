# The paper scene through Xtion-like sensors (noise, holes, unsynchronized sensors) with
# the parts stacked (xtion_stacked: noisier in depth than the real sensor, so that the
# truer xtion preset does not pass the method's gates for it), every frame
# (accuracy.paper_scene_xtion_sensors; every 10th in the sanitizer build). Measured, the
# worse of every frame and every 10th: zero-crossing 0.990853 / 0.950831 / 0.998216 /
# 37.13 dB, flicker 0.130 levels (0.098 on every frame); paper 0.991669 / 0.948763 /
# 0.997333 / 36.16 dB; above homography by 18.48 dB and inpainting by 18.20 (zero-crossing,
# every frame). Each threshold keeps the stated margin below that (a quarter of what a
# proportion misses, of the flicker, 0.5 dB), except the zero-crossing precision and
# recall, which are the precision issue's goals (0.99 and 0.95) with thinner margins
# (docs/gate_margins.md). Before the visibility rule's region changes (docs/method.md#visibility)
# the zero-crossing precision was 0.98608.
# Scored against the arm-free view in the center sensor's colors, the past image alone is
# the static scene's background up to its noise: on a static scene no gate asks the
# pipeline to beat it; the changing scenes' gates do (changing_scenes.yaml).
gates:
  - {figure: precision, mode: zero-crossing, min: 0.99, margin: 0.0008}
  - {figure: recall, mode: zero-crossing, min: 0.95, margin: 0.0008}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9977, margin: 0.0005}
  - {figure: psnr_db, mode: zero-crossing, min: 36.63, margin: 0.5}
  - {figure: flicker.levels, mode: zero-crossing, max: 0.16, margin: 0.03}
  - {figure: precision, mode: paper, min: 0.9895, margin: 0.0021}
  - {figure: recall, mode: paper, min: 0.9359, margin: 0.0128}
  - {figure: class_c_detection, mode: paper, min: 0.9966, margin: 0.0007}
  - {figure: psnr_db, mode: paper, min: 35.65, margin: 0.5}
  # Above the baselines by the zero-crossing mode's lead, every frame, less 0.5 dB.
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 17.98, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 17.7, margin: 0.5}
