# The hexagon grasp of thesis Fig. 3.7B as 01_hexagon_grasp runs it on the WAM:
#   01_hexagon_grasp --scene examples/scenes/hexagon.yaml
# reproduces the built-in run exactly. Copy it to change the scene or the task
# (vistask/config/scene_file.hpp). SI units: metres, radians; degrees only where a key
# says _deg; pixels where it says _px.
arm: wam                           # wam, jaco or viper850

scene:                             # robots::HexagonSceneParams
  grasp_w: [0.60, 0.0, 0.10]       # grasp-frame origin in the world frame w [m]
  approach_w: [1.0, 0.0, -0.7]     # approach direction z_g in w (normalised)
  closing_w: [0.0, 1.0, 0.0]       # finger-closing direction y_g in w
  apothem: 0.025                   # half the distance across the hexagon's flats [m]
  length: 0.06                     # length of the bar [m]
  contact_depth: 0.13              # from e to the finger contacts along z_g [m]
  approach_offset: 0.08            # how far back along z_g the approach stage stops [m]
  pregrasp_back: 0.15              # start pose: back along z_g [m] ...
  pregrasp_up: 0.06                # ... and up (world z) [m]
  camera_distance: 1.0             # cameras from the middle of the approach path [m]
  camera_elevation_deg: 40.0       # viewing direction above the closing direction [deg]
  baseline: 0.35                   # between the two cameras, along the approach [m]
  intrinsics: {px: 800.0, py: 800.0, u0: 320.0, v0: 240.0}   # both cameras [px]

# Markers the terms can name: p1..p4 on the gripper; p5, p6 (contacts), h1..h4 (bar edges
# L1 = (h1, h2), L2 = (h3, h4)) and p5_pre, p6_pre (approach targets) in the world.
stages:
  - name: approach
    tolerance_px: 2.0              # RMS error at which the stage has converged [px]
    max_iterations: 300
    task:                          # thesis eq. 3.8 with the approach targets
      - point_to_point: [p1, p5_pre]
      - point_to_point: [p3, p6_pre]
      - point_to_line: [p2, h1, h2]
      - point_to_line: [p4, h3, h4]
  - name: grasp
    tolerance_px: 0.25
    max_iterations: 300
    task:                          # thesis eq. 3.8
      - point_to_point: [p1, p5]
      - point_to_point: [p3, p6]
      - point_to_line: [p2, h1, h2]
      - point_to_line: [p4, h3, h4]
