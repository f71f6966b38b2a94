# Scenes that change after the past image was taken (scenes/changing; accuracy.changed_*),
# every 15th frame, zero-crossing mode. Inside the changed region the past image is stale,
# and the pipeline, which fills from the side sensors where it can, beats the past image
# alone there. The background memory (docs/method.md#background-memory) and the other
# parts beyond the paper keep the stale fraction and the PSNR in the changed region where
# they were measured (README.md, "Beyond the paper"), with a small margin. With every part
# off they were 0.175 and 22.96 dB (block_falls, perfect), 0.274 and 19.65 (xtion_stacked),
# 0.292 and 22.55 (lights_dim, perfect), 0.366 and 21.31 (xtion_stacked); no method that uses only what
# the sensors saw gets below 0.099 (block_falls) and 0.235 (lights_dim):
# changed.unseen_since_change.
gates:
  - {figure: changed.psnr_db, mode: zero-crossing, beats: past_only}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.112, scene: block_falls, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 25.2, scene: block_falls, sensor: perfect}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.117, scene: block_falls, sensor: xtion_stacked}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 23.75, scene: block_falls, sensor: xtion_stacked}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.243, scene: lights_dim, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 23.2, scene: lights_dim, sensor: perfect}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.254, scene: lights_dim, sensor: xtion_stacked}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 22.9, scene: lights_dim, sensor: xtion_stacked}
