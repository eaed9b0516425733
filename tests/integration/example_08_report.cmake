# ctest driver of example 08's --report. Variables: PROGRAM (the example), DIR (the report
# folder) and REFUSED (ON: DIR cannot be created, and the example must say so on stderr and
# exit with code 1 before the run starts, with nothing on stdout).
#
# Otherwise the folder is emptied, the example runs on seed 2 and must exit with 0, print
# "report: DIR/report.md (N images)", and leave report.md (a vistask::report page), the
# timeline (transitions and gestures), the trace (its header and a row per cycle), and N
# images of which one is of an object's selection and one of a question.
if(REFUSED)
  execute_process(COMMAND ${PROGRAM} --seed 2 --report ${DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "1")
    message(FATAL_ERROR "exit code ${rc}, expected 1\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(NOT err MATCHES "cannot create the report folder '${DIR}'")
    message(FATAL_ERROR "stderr does not say why:\n${err}")
  endif()
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "the run started:\n${out}")
  endif()
  message(STATUS "refused with code 1: ${err}")
  return()
endif()

file(REMOVE_RECURSE ${DIR})
execute_process(COMMAND ${PROGRAM} --seed 2 --report ${DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "exit code ${rc}, expected 0")
endif()
if(NOT out MATCHES "report: ${DIR}/report.md \\(([0-9]+) images\\)")
  message(FATAL_ERROR "the output does not say the report was written")
endif()
set(images ${CMAKE_MATCH_1})

file(GLOB pngs ${DIR}/*.png)
list(LENGTH pngs found)
if(NOT found EQUAL images OR images EQUAL 0)
  message(FATAL_ERROR "${found} images in ${DIR}, the output says ${images}")
endif()
file(GLOB selections ${DIR}/sel_*_object.png)
file(GLOB questions ${DIR}/ask_*.png)
if(NOT selections OR NOT questions)
  message(FATAL_ERROR "no image of an object's selection or of a question in ${DIR}")
endif()

if(NOT EXISTS ${DIR}/report.md)
  message(FATAL_ERROR "no report.md in ${DIR}")
endif()
file(READ ${DIR}/timeline.txt timeline)
foreach(line "gesture +pointing" "transition +initial +--pointing--> save_hit"
             "transition +is_this +--converged--> ask" "image +sel_01_object.png")
  if(NOT timeline MATCHES "${line}")
    message(FATAL_ERROR "timeline.txt has no line matching '${line}'")
  endif()
endforeach()

file(STRINGS ${DIR}/trace.csv rows)
list(LENGTH rows n)
list(GET rows 0 header)
if(NOT header MATCHES "^t,state,gesture,tracked,hand_x_k,hand_y_k,hand_z_k,q0,.*,tip_x_w,tip_y_w,tip_z_w,held$"
   OR n LESS 100)
  message(FATAL_ERROR "trace.csv: header '${header}', ${n} lines")
endif()
