arm: wam
scene:
  grasp_w: [0.60, 0.0, 0.10]
  approach_w: [1.0, 0.0, -0.7]
stages:
  - name: grasp
    tolerance_px: 0.25
    task:
      - point_to_point: [p1, p5]
      - point_to_line: [p2, h1, h9]
