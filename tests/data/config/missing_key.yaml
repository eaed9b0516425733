arm: wam
scene:
  approach_w: [1.0, 0.0, -0.7]
stages:
  - name: grasp
    tolerance_px: 0.25
    task:
      - point_to_point: [p1, p5]
