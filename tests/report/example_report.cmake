# ctest driver of an example's report. Variables: PROGRAM (the example), ARGS (its options,
# a ;-list), DIR (the report folder), CHECK (check_report) and CODE (the exit status
# expected, 0 by default). The folder is emptied, the example runs with --report DIR and
# must exit with CODE and say where the page is; then check_report checks the page: every
# file it names is there and every camera image has a legend.
if(NOT DEFINED CODE)
  set(CODE 0)
endif()
file(REMOVE_RECURSE ${DIR})
execute_process(COMMAND ${PROGRAM} ${ARGS} --report ${DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${CODE}")
  message(FATAL_ERROR "exit status '${rc}', expected ${CODE}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT out MATCHES "report: ${DIR}/report.md")
  message(FATAL_ERROR "the output does not say where the report is:\n${out}")
endif()
execute_process(COMMAND ${CHECK} ${DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "${err}")
endif()
message(STATUS "${out}")
