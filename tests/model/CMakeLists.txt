# GoogleTest suites of model/ (doc 00: one test file per source file).
tricert_add_test(model_control_plant_test SOURCES control_plant_test.cc LIBS tricert_model)
tricert_add_test(model_aerodynamics_test SOURCES aerodynamics_test.cc LIBS tricert_model)
tricert_add_test(model_rotation_test SOURCES rotation_test.cc LIBS tricert_model)
tricert_add_test(model_aero_polar_test SOURCES aero_polar_test.cc LIBS tricert_model)
tricert_add_test(model_full_plant_test SOURCES full_plant_test.cc LIBS tricert_model)
tricert_add_test(model_trim_test SOURCES trim_test.cc LIBS tricert_model)
# Replaces the global operator new: a program of its own.
tricert_add_test(model_full_plant_no_heap_test SOURCES full_plant_no_heap_test.cc LIBS tricert_model)
