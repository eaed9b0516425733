vistask_add_test(test_vs
  SOURCES test_adaptive_gain.cpp test_broyden.cpp test_uvs_law.cpp test_exploration.cpp
          test_servo_loop.cpp test_servo_loop_hostile.cpp test_servo_loop_camera.cpp test_trace.cpp test_ibvs.cpp
          test_interaction.cpp test_command.cpp test_stage.cpp test_servo_loop_tasks.cpp test_state_machine.cpp test_priority_law.cpp test_windowed_estimator.cpp test_feature_broyden.cpp test_admittance.cpp test_pbvs.cpp test_stop_cause.cpp
  LIBS vistask::vs visp_vs)

# The fast paths of the UVS and priority laws against SVD references, and their steady
# state without heap allocation: its own binary, since it replaces the global operator new.
vistask_add_test(test_law_reference
  SOURCES test_law_reference.cpp
  LIBS vistask::vs)
