# The rig runs of the sanitizer build (accuracy.<rig>_rig_runs): frames 130 to 133 of the
# paper scene, zero-crossing mode, on each of the rigs of tests/gates/rig_*.yaml, gated by
# the worst rig's figures on those frames less the stated margins. Measured (precision /
# recall / class-c detection, PSNR, lead over homography and inpainting):
#   misaligned 0.99454 / 0.98944 / 0.99146, 39.98 dB, 19.66, 21.40
#   toed in    0.99691 / 0.99006 / 0.99464, 42.36 dB, 25.36, 23.78
#   distorted  0.99801 / 0.98639 / 0.99812, 32.84 dB, 14.11, 14.28
#   unequal    0.99894 / 0.99452 / 0.99882, 47.97 dB, 25.69, 29.73
#   unequal focal lengths 0.99698 / 0.99041 / 0.99696, 38.21 dB, 19.66, 19.97
gates:
  - {figure: precision, mode: zero-crossing, min: 0.9931, margin: 0.0014}
  - {figure: recall, mode: zero-crossing, min: 0.9829, margin: 0.0034}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.9893, margin: 0.0021}
  - {figure: psnr_db, mode: zero-crossing, min: 32.34, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: homography, by: 13.61, margin: 0.5}
  - {figure: psnr_db, mode: zero-crossing, beats: inpaint, by: 13.77, margin: 0.5}
