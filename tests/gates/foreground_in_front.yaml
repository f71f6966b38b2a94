# Something in front of the arm (scenes/hard/lamp_in_front.yaml): where the lamp hides the
# arm from the center sensor, the pipeline keeps the live pixel; the arm area matches the
# simulator's visible arm (accuracy.foreground_in_front_of_the_arm).
gates:
  - {figure: arm_area.foreground_kept, mode: zero-crossing, min: 0.99}
  - {figure: arm_area.iou, mode: zero-crossing, min: 0.99}
