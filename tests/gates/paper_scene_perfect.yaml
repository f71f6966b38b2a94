# The paper scene (scenes/paper_debris.yaml) with perfect sensors, all 271 frames: the
# demo's evaluation (accuracy.paper_scene_perfect_sensors). The zero-crossing mode's gates
# are the validation goals; the paper mode is gated just below what it reaches with its
# pixel thresholds. README.md, "Validation", gives what each reaches and its margin.
gates:
  - {figure: precision, mode: zero-crossing, min: 0.995}
  - {figure: recall, mode: zero-crossing, min: 0.99}
  - {figure: class_c_detection, mode: zero-crossing, min: 0.95}
  - {figure: psnr_db, mode: zero-crossing, min: 35}
  - {figure: precision, mode: paper, min: 0.99}
  - {figure: recall, mode: paper, min: 0.99}
  - {figure: class_c_detection, mode: paper, min: 0.985}
  - {figure: psnr_db, mode: paper, min: 38.5}
  # Both modes' covers beat the two baselines that use no depth.
  - {figure: psnr_db, beats: homography}
  - {figure: psnr_db, beats: inpaint}
