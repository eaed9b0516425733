# cmake -DPROGRAM=01_hexagon_grasp -DSCENE=hexagon.yaml -DDIR=<folder> -P scene_file_run.cmake
# The built-in run and the run from the scene file: the same stdout (but for the report
# folder's name) and the same trace.csv, byte for byte.
file(REMOVE_RECURSE ${DIR})
execute_process(COMMAND ${PROGRAM} --report ${DIR}/built_in RESULT_VARIABLE code_a
                OUTPUT_VARIABLE out_a ERROR_VARIABLE err_a TIMEOUT 120)
execute_process(COMMAND ${PROGRAM} --scene ${SCENE} --report ${DIR}/file RESULT_VARIABLE code_b
                OUTPUT_VARIABLE out_b ERROR_VARIABLE err_b TIMEOUT 120)
if(NOT code_a STREQUAL "0" OR NOT code_b STREQUAL "0")
  message(FATAL_ERROR "exit status ${code_a} (built in) and ${code_b} (file)\n${err_a}\n${err_b}")
endif()
string(REPLACE "${DIR}/built_in" "DIR" out_a "${out_a}")
string(REPLACE "${DIR}/file" "DIR" out_b "${out_b}")
if(NOT out_a STREQUAL out_b)
  message(FATAL_ERROR "stdout differs:\nbuilt in:\n${out_a}\nfrom ${SCENE}:\n${out_b}")
endif()
if(NOT out_a MATCHES "stage grasp +Converged")
  message(FATAL_ERROR "the grasp did not converge:\n${out_a}")
endif()
file(SHA256 ${DIR}/built_in/trace.csv trace_a)
file(SHA256 ${DIR}/file/trace.csv trace_b)
if(NOT trace_a STREQUAL trace_b)
  message(FATAL_ERROR "trace.csv differs")
endif()
file(STRINGS ${DIR}/file/trace.csv rows)
list(LENGTH rows n)
message(STATUS "same stdout and the same trace.csv (${n} lines)")
