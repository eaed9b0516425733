arm: wam
scene: {grasp_w: [0.60, 0.0, 0.10]
stages: []
