# How the paper scene degrades as the Xtion model's random parts grow (noise level 1 is
# the preset), over three noise seeds.
#   halfdr sweep --grid scenes/sweeps/noise_levels.yaml --out noise_levels.jsonl
sweep:
  scenes: [../paper_debris.yaml]
  sensors: [xtion]
  noise_levels: [0, 0.5, 1, 2, 4]
  modes: [zero-crossing, paper]
  seeds: [1, 2, 3]
  every: 10
