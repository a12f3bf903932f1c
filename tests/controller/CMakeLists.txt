# GoogleTest suites of controller/ (doc 00: one test file per source file). They link the
# extended scalar list (interval, MPFR; tests/common/scalar_types.h) when it is built.
tricert_add_test(controller_blf_channel_test SOURCES blf_channel_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_blf_controller_test SOURCES blf_controller_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_gains_test SOURCES gains_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_command_filter_test SOURCES command_filter_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_no_heap_test SOURCES no_heap_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_pid_controller_test SOURCES pid_controller_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_allocation_test SOURCES allocation_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_transition_manager_test SOURCES transition_manager_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_path_test SOURCES path_test.cc LIBS tricert_controller)
tricert_add_test(controller_transition_controller_test SOURCES transition_controller_test.cc LIBS tricert_controller tricert_extended_scalars)
tricert_add_test(controller_controller_concept_test SOURCES controller_concept_test.cc LIBS tricert_controller tricert_extended_scalars)
# GCC 12.2 at -O3 miscompiles BlfControllerScalarTest.MatchesDoubleReference once this file
# grew the every-scalar tests: the SLP vectorizer stores the pre-rounding doubles into the
# double copy of the float reference (refd.pos[i] = ref.pos[i] held 9.30224363569 instead of
# the float 9.30224323273, seen in gdb), so the float-vs-double bound failed at k = 462, 886.
# Passes at -O2 and with -fno-tree-slp-vectorize; the library's results are bit-identical to
# the previous build's (checked with a driver on the same draws).
set_source_files_properties(blf_controller_test.cc PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
