# The noise-level sweep with every part beyond the paper off (the "before" columns).
#   halfdr sweep --grid scenes/sweeps/noise_levels_without.yaml --out noise_levels_without.jsonl
sweep:
  scenes: [../paper_debris.yaml]
  sensors: [xtion]
  noise_levels: [0, 0.5, 1, 2, 4]
  modes: [zero-crossing, paper]
  seeds: [1, 2, 3]
  every: 10
  parameters: without_beyond_paper.yaml
