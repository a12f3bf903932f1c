# GoogleTest suites of controller/ (doc 00: one test file per source file).
tricert_add_test(controller_blf_channel_test SOURCES blf_channel_test.cc LIBS tricert_controller)
tricert_add_test(controller_blf_controller_test SOURCES blf_controller_test.cc LIBS tricert_controller)
tricert_add_test(controller_gains_test SOURCES gains_test.cc LIBS tricert_controller)
tricert_add_test(controller_command_filter_test SOURCES command_filter_test.cc LIBS tricert_controller)
tricert_add_test(controller_no_heap_test SOURCES no_heap_test.cc LIBS tricert_controller)
tricert_add_test(controller_pid_controller_test SOURCES pid_controller_test.cc LIBS tricert_controller)
