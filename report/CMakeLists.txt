# vistask::report: report folders of servo runs, for examples and users' programs alike. The
# trace as CSV with columns labelled from the task's row metadata, a gnuplot plot of the
# error with the stages and their tolerances, camera images with legended overlays, a
# report.md tying them together, and a progress bar for long runs. It draws on images the
# caller renders or grabs: it never links the simulation (robots).
vistask_add_module(report
  SOURCES
    src/columns.cpp
    src/stage_log.cpp
    src/trace_csv.cpp
    src/error_plot.cpp
    src/overlay.cpp
    src/report.cpp
    src/progress.cpp
  PUBLIC vistask::core vistask::tasks vistask::vs visp_core
  PRIVATE visp_io)
