# The held-out benchmark (scenes/sweeps/heldout.yaml): every scene kind at eight seeds,
# perfect sensors, zero-crossing mode, orbit frames 90 and 150; every frame's pixels
# pooled per kind and over all (pool:). The goals: pooled precision 0.995 and recall 0.98,
# and no kind's pooled precision below 0.99. Measured when the gates were written: all
# 0.99834 / 0.98931; the lowest kind, rods, 0.99434 (docs/results.md, "Held-out benchmark").
# Margins as elsewhere: a quarter of what the figure misses of 1.
gates:
  - {figure: precision, pool: all, min: 0.995, margin: 0.0004}
  - {figure: recall, pool: all, min: 0.98, margin: 0.0026}
  - {figure: precision, pool: u_channel, min: 0.99, margin: 0.0004}
  - {figure: precision, pool: bin, min: 0.99, margin: 0.0003}
  - {figure: precision, pool: stairs, min: 0.99, margin: 0.0003}
  - {figure: precision, pool: pipes, min: 0.99, margin: 0.0002}
  - {figure: precision, pool: debris_pile, min: 0.99, margin: 0.0005}
  - {figure: precision, pool: overhang, min: 0.99, margin: 0.0001}
  - {figure: precision, pool: arm_close, min: 0.99, margin: 0.0001}
  - {figure: precision, pool: debris_near_board, min: 0.99, margin: 0.0005}
  - {figure: precision, pool: tower, min: 0.99, margin: 0.0003}
  - {figure: precision, pool: pile, min: 0.99, margin: 0.0004}
  - {figure: precision, pool: rods, min: 0.99, margin: 0.0014}
  - {figure: precision, pool: plates, min: 0.99, margin: 0.0004}
