# The pipeline's parameters with every part beyond the paper off: the side depths as the
# sensors give them, no background memory (the past image alone), no color transfer.
# The findings' "before" columns: the grids *_without.yaml give it to every run.
#   halfdr eval --params scenes/sweeps/without_beyond_paper.yaml ...
params:
  smooth_depth: 0
  close_gap_px: 0
  shadow_fill_px: 0
  memory: 0
  color_transfer: 0
