# GoogleTest suites of optimize/ (issue 15).
tricert_add_test(optimize_aquila_test SOURCES aquila_test.cc LIBS tricert_optimize)
