# cmake -DCOMMAND=<program;args...> -DCODE=<exit status> [-DSTDOUT=<regex>] [-DSTDERR=<regex>]
#       -P expect_status.cmake
# Runs the program and checks its exit status (a signal or a timeout is text, not a number,
# and fails), that a failure says at most one line on stderr, and the regexes.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 120)
if(NOT code STREQUAL "${CODE}")
  message(FATAL_ERROR "exit status '${code}', expected ${CODE}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT CODE EQUAL 0 AND NOT err STREQUAL "")
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1)
    message(FATAL_ERROR "stderr is not one line:\n${err}")
  endif()
endif()
if(DEFINED STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "stderr does not match '${STDERR}':\n${err}")
endif()
if(DEFINED STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "stdout does not match '${STDOUT}':\n${out}")
endif()
