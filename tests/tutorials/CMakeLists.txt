# The tutorials' code (docs/tutorial_*.md): each tutorial quotes a test of this folder, so
# that the code it shows compiles and runs with the suite.
vistask_add_test(test_tutorials
  SOURCES
    tutorial_primitive.cpp
    tutorial_robot.cpp
    tutorial_eye_to_hand.cpp
    tutorial_servo_tuning.cpp
    troubleshooting_page.cpp
  LIBS vistask::tasks vistask::vs vistask::robots visp_robot)
target_compile_definitions(test_tutorials PRIVATE VISTASK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The code blocks of each tutorial are the marked parts of its source, character for
# character.
foreach(t primitive robot eye_to_hand)
  add_test(NAME tutorial_${t}_snippets
           COMMAND ${CMAKE_COMMAND} -DMARKDOWN=${PROJECT_SOURCE_DIR}/docs/tutorial_${t}.md
                   -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
endforeach()
add_test(NAME tutorial_servo_tuning_snippets
         COMMAND ${CMAKE_COMMAND} -DMARKDOWN=${PROJECT_SOURCE_DIR}/docs/servo_tuning.md
                 -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
