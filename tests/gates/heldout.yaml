# The held-out benchmark (scenes/sweeps/heldout.yaml): every scene kind at eight seeds,
# perfect sensors, zero-crossing mode, orbit frames 90 and 150; every frame's pixels
# pooled per kind and over all (pool:). The goals: pooled precision 0.995 and recall 0.98,
# and no kind's pooled precision below 0.99. Measured when the gates were written: all
# 0.99834 / 0.98931; the lowest kind, rods, 0.99434 (docs/results.md, "Held-out benchmark").
# The goals stay the floor; each threshold is the last measured figure (all 0.99840 /
# 0.98974, rods 0.99434, the others 0.99810 to 0.99951) less its margin, as elsewhere a
# quarter of what the figure misses of 1, rounded away from it (docs/gate_margins.md).
gates:
  - {figure: precision, pool: all, min: 0.9979, margin: 0.0004}
  - {figure: recall, pool: all, min: 0.9871, margin: 0.0025}
  - {figure: precision, pool: u_channel, min: 0.9982, margin: 0.00034}
  - {figure: precision, pool: bin, min: 0.9985, margin: 0.00028}
  - {figure: precision, pool: stairs, min: 0.9987, margin: 0.00024}
  - {figure: precision, pool: pipes, min: 0.9988, margin: 0.00023}
  - {figure: precision, pool: debris_pile, min: 0.9978, margin: 0.00043}
  - {figure: precision, pool: overhang, min: 0.9993, margin: 0.00012}
  - {figure: precision, pool: arm_close, min: 0.9992, margin: 0.00015}
  - {figure: precision, pool: debris_near_board, min: 0.9976, margin: 0.00047}
  - {figure: precision, pool: tower, min: 0.9983, margin: 0.00033}
  - {figure: precision, pool: pile, min: 0.9979, margin: 0.0004}
  - {figure: precision, pool: rods, min: 0.9929, margin: 0.0014}
  - {figure: precision, pool: plates, min: 0.9979, margin: 0.00041}
