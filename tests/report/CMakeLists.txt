vistask_add_test(test_report
  SOURCES test_columns.cpp test_trace_csv.cpp test_error_plot.cpp test_report.cpp test_progress.cpp
  LIBS vistask::report visp_robot)
