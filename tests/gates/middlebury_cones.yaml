# Real photographs: the Middlebury Cones pair imported with f = 1000 px, b = 100 mm and the
# synthetic arm of seed 1, run one-sided (accuracy.middlebury_cones). The goals: 27.5 dB on
# the arm pixels the left view truly sees and 10 dB above inpainting there, precision and
# recall 0.99 in zero-crossing mode; recall 0.95 at precision 0.99 in paper mode. Measured:
# 28.50 dB, 12.34 dB above inpainting, zero-crossing 0.99398 / 0.99061, paper 0.99190 /
# 0.95323. The PSNRs and the zero-crossing precision keep their stated margins (0.5 dB, a
# quarter of what it misses); zero-crossing recall and both paper figures stay at their
# goals, with thinner margins than stated (docs/gate_margins.md).
gates:
  - {figure: psnr_db_by_true_class.pipeline.a_left_only, mode: zero-crossing, min: 28.0, margin: 0.5}
  - {figure: psnr_db_by_true_class.pipeline.a_left_only, mode: zero-crossing, beats: inpaint, by: 11.83, margin: 0.5}
  - {figure: precision, mode: zero-crossing, min: 0.9924, margin: 0.0015}
  - {figure: recall, mode: zero-crossing, min: 0.99, margin: 0.0023}
  - {figure: precision, mode: paper, min: 0.99, margin: 0.002}
  - {figure: recall, mode: paper, min: 0.95, margin: 0.0117}
