# Two cameras of a stereo rig, eye-to-hand (pose wMc), and a wrist camera (pose eMc).
cameras:
  - name: left
    intrinsics: {px: 800.0, py: 810.0, u0: 320.0, v0: 240.0}
    mount: eye_to_hand
    pose: {t: [0.6, -0.2, 0.9], theta_u: [3.0, 0.0, 0.0]}
  - name: wrist
    intrinsics: {px: 600.0, py: 600.0, u0: 320.0, v0: 240.0}
    width: 1280
    height: 960
    mount: eye_in_hand
    pose: {t: [0.0, 0.0, 0.05], theta_u: [0.0, 0.0, 0.0]}
