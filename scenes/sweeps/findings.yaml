# The sweep behind the findings (docs/results.md): every scene with perfect and with Xtion-like
# sensors, both modes, every 10th frame of the orbit.
#   halfdr sweep --grid scenes/sweeps/findings.yaml --out findings.jsonl
#   halfdr report findings.jsonl --out findings_report
sweep:
  scenes:
    - ../paper_debris.yaml
    - ../hard/u_channel.yaml
    - ../hard/bin.yaml
    - ../hard/stairs.yaml
    - ../hard/pipes.yaml
    - ../hard/debris_pile.yaml
    - ../hard/overhang.yaml
    - ../hard/arm_close.yaml
    - ../hard/debris_near_board.yaml
    - ../changing/arm_pushes_debris.yaml
    - ../changing/block_falls.yaml
    - ../changing/lights_dim.yaml
  sensors: [perfect, xtion]
  modes: [zero-crossing, paper]
  every: 10
