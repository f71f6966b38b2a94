# Real photographs: the Middlebury Cones pair imported with f = 1000 px, b = 100 mm and the
# synthetic arm of seed 1, run one-sided (accuracy.middlebury_cones). Zero-crossing: 27.5 dB
# on the arm pixels the left view truly sees and 10 dB above inpainting there, precision
# and recall 0.99; paper mode: recall 0.95 at precision 0.99.
gates:
  - {figure: psnr_db_by_true_class.pipeline.a_left_only, mode: zero-crossing, min: 27.5}
  - {figure: psnr_db_by_true_class.pipeline.a_left_only, mode: zero-crossing, beats: inpaint, by: 10}
  - {figure: precision, mode: zero-crossing, min: 0.99}
  - {figure: recall, mode: zero-crossing, min: 0.99}
  - {figure: precision, mode: paper, min: 0.99}
  - {figure: recall, mode: paper, min: 0.95}
