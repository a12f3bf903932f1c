# The firmware numerics analysis (firmware/numerics.h) and its recorder.
tricert_add_test(firmware_numerics_test SOURCES numerics_test.cc LIBS tricert_numerics)
