# Something in front of the arm (scenes/hard/lamp_in_front.yaml): where the lamp hides the
# arm from the center sensor, the pipeline keeps the live pixel; the arm area matches the
# simulator's visible arm (accuracy.foreground_in_front_of_the_arm). Measured every 5th
# frame: 0.999987 kept, IoU 0.999985; the thresholds keep a quarter of what each misses.
gates:
  - {figure: arm_area.foreground_kept, mode: zero-crossing, min: 0.99998, margin: 0.0000033}
  - {figure: arm_area.iou, mode: zero-crossing, min: 0.99998, margin: 0.0000037}
