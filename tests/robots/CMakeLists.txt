vistask_add_test(test_robots
  SOURCES
    test_dh_kinematics.cpp
    test_viper850_kinematics.cpp
    test_arm_models.cpp
    test_simulated_arm.cpp
    test_camera.cpp
    test_look_at.cpp
    test_pixel_noise.cpp
    test_camera_rig.cpp
    test_image_renderer.cpp
    test_rgbd_sensor.cpp
    test_tabletop_scene.cpp
  LIBS vistask::robots visp_detection)
