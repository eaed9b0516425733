# ctest driver: every example refuses a report folder it cannot make, before its run.
# Variables: PROGRAMS (the examples, a ;-list of paths) and WORK (a scratch folder). Each is
# run with --report WORK/file/report, a folder under a regular file (which nobody, root
# included, can make): it must exit with status 1 (not a signal), within 10 s (the longest
# example runs 28 s), with one line on stderr naming the folder, and nothing on stdout (the
# run did not start).
file(REMOVE_RECURSE ${WORK})
file(WRITE ${WORK}/file "not a folder\n")
set(dir ${WORK}/file/report)
foreach(program IN LISTS PROGRAMS)
  get_filename_component(name ${program} NAME)
  execute_process(COMMAND ${program} --report ${dir} TIMEOUT 10
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "1")
    message(FATAL_ERROR "${name}: exit status '${rc}', expected 1\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1 OR NOT err MATCHES "^${name}: cannot create the report folder '${dir}'")
    message(FATAL_ERROR "${name}: stderr is not one line naming the folder:\n${err}")
  endif()
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "${name}: the run started:\n${out}")
  endif()
  message(STATUS "${name}: refused with status 1: ${err}")
endforeach()
