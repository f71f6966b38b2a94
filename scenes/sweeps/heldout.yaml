# The held-out benchmark: scenes nobody tuned the method on. Every kind `halfdr scene
# generate` builds, at eight seeds each, with perfect sensors and the default parameters,
# a few frames of the orbit's working part each. The seeds were chosen once, when the grid
# was written, and are never changed for a figure's sake.
#   halfdr sweep --grid scenes/sweeps/heldout.yaml --out heldout.jsonl --gate tests/gates/heldout.yaml
# The gates pool every frame's pixels per kind and over all (docs/results.md, "Held-out benchmark").
sweep:
  generated:
    kinds: [u_channel, bin, stairs, pipes, debris_pile, overhang, arm_close, debris_near_board, tower, pile, rods, plates]
    seeds: [3, 17, 29, 41, 58, 73, 86, 97]
  sensors: [perfect]
  modes: [zero-crossing]
  frames: "90:210"
  every: 60
