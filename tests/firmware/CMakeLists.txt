# GoogleTest suites of firmware/ (doc 05, issue 13): the number types of the chip and the
# numerics analysis. They need the extended scalar list (the analysis types).
if(TRICERT_EXTENDED_SCALARS)
  tricert_add_test(firmware_float32_enclosure_test SOURCES float32_enclosure_test.cc
                   LIBS tricert_float32_bound tricert_controller tricert_interval tricert_extended_scalars)
endif()
