cameras:
  - name: left
    intrinsics: {px: 800.0, py: 800.0, u0: 320.0, v0: 240.0}
    mount: on_the_wall
    pose: {t: [0.6, -0.2, 0.9], theta_u: [3.0, 0.0, 0.0]}
