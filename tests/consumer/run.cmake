# ctest driver: install the build tree into a scratch prefix, then configure, build and run
# a consumer project (tests/consumer, tests/consumer/tasks_vs,
# tests/consumer/default_servo) against it. Variables:
# BUILD_DIR, SOURCE_DIR, WORK_DIR, FLAGS (the sanitizer flags the installed libraries were
# built with, if any; a ;-list) and FORBIDDEN_PACKAGES (a ;-list of packages the consumer's
# configure must not search for: the run fails when the configure log shows a search for one
# of them, or when the consumer's cache holds its <package>_DIR).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
string(REPLACE ";" " " flags "${FLAGS}")
set(debug_find "")
if(FORBIDDEN_PACKAGES)
  # Every find_package() of these packages, wherever it is called from (the consumer or
  # vistask's config), prints a "CMake Debug Log" block naming the package.
  string(REPLACE ";" "," names "${FORBIDDEN_PACKAGES}")
  set(debug_find "--debug-find-pkg=${names}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build ${debug_find}
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                        "-DCMAKE_CXX_FLAGS=${flags}" "-DCMAKE_EXE_LINKER_FLAGS=${flags}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(WRITE ${WORK_DIR}/configure.log "${out}${err}")
message("${out}${err}")
if(rc)
  message(FATAL_ERROR "configuring the consumer against the installed vistask failed (${rc})")
endif()
if(FORBIDDEN_PACKAGES)
  file(STRINGS ${WORK_DIR}/build/CMakeCache.txt cache REGEX "^[A-Za-z0-9_]+_DIR:")
  foreach(package IN LISTS FORBIDDEN_PACKAGES)
    # Module mode logs "... paths for Find<package>.cmake", config mode "... locations for
    # <package>'s Config module".
    if("${out}${err}" MATCHES
       "find_package considered the following [a-z]+ for (Find)?${package}[.']")
      message(FATAL_ERROR "the consumer's configure searched for ${package}, which it must "
                          "not need (log: ${WORK_DIR}/configure.log)")
    endif()
    if("${cache}" MATCHES "(^|;)${package}_DIR:")
      message(FATAL_ERROR "the consumer's cache holds ${package}_DIR: its configure searched "
                          "for ${package}, which it must not need")
    endif()
  endforeach()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2 RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer program failed (${rc})")
endif()
