stages:
  - name: reach
    tolerance_px: 0.5
    max_iterations: 120
    task:
      - point_to_point: [tip, goal]
      - point_to_target: {feature: tip, target_px: [320.5, 200.0]}
