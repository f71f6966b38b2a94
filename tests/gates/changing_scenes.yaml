# Scenes that change after the past image was taken (scenes/changing; accuracy.changed_*),
# every 15th frame, zero-crossing mode. Inside the changed region the past image is stale,
# and the pipeline, which fills from the side sensors where it can, beats the past image
# alone there. The background memory (docs/method.md#background-memory) and the other
# parts beyond the paper keep the stale fraction and the PSNR in the changed region where
# they were measured (docs/pipeline.md, "Beyond the paper"): at most 0.002 (0.2 %) more stale
# pixels and 0.2 dB less, the tolerance the precision issue sets for the changing scenes.
# Measured: block_falls 0.04084 / 25.45 dB (perfect), 0.04695 / 24.45 (xtion_stacked),
# since its third block no longer starts 20 mm inside the first (scene check refuses that;
# before: 0.10709 / 25.29 and 0.11272 / 23.84, and the figures below for block_falls);
# lights_dim 0.23804 / 23.31 (perfect), 0.24919 / 22.99 (xtion_stacked); the pipeline's
# smallest lead over the past image alone 5.25 dB (lights_dim, xtion_stacked). With every
# part off they were 0.175 and 22.96 dB (block_falls, perfect), 0.274 and 19.65
# (xtion_stacked), 0.292 and 22.55 (lights_dim, perfect), 0.366 and 21.31 (xtion_stacked);
# no method that uses only what the sensors saw gets below 0.099 (block_falls) and 0.235
# (lights_dim): changed.unseen_since_change.
gates:
  # The lead over the past image alone, each run's measured lead less 0.5 dB: block_falls
  # 12.35 dB (perfect) and 11.43 (xtion_stacked), lights_dim 5.55 and 5.24.
  - {figure: changed.psnr_db, mode: zero-crossing, beats: past_only, by: 11.84, margin: 0.5, scene: block_falls, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, beats: past_only, by: 10.93, margin: 0.5, scene: block_falls, sensor: xtion_stacked}
  - {figure: changed.psnr_db, mode: zero-crossing, beats: past_only, by: 5.04, margin: 0.5, scene: lights_dim, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, beats: past_only, by: 4.74, margin: 0.5, scene: lights_dim, sensor: xtion_stacked}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.0429, margin: 0.002, scene: block_falls, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 25.24, margin: 0.2, scene: block_falls, sensor: perfect}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.0490, margin: 0.002, scene: block_falls, sensor: xtion_stacked}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 24.25, margin: 0.2, scene: block_falls, sensor: xtion_stacked}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.2401, margin: 0.002, scene: lights_dim, sensor: perfect}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 23.1, margin: 0.2, scene: lights_dim, sensor: perfect}
  - {figure: changed.pipeline_from_stale, mode: zero-crossing, max: 0.2512, margin: 0.002, scene: lights_dim, sensor: xtion_stacked}
  - {figure: changed.psnr_db, mode: zero-crossing, min: 22.79, margin: 0.2, scene: lights_dim, sensor: xtion_stacked}
