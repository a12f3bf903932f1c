# GoogleTest suites of model/ (doc 00: one test file per source file).
tricert_add_test(model_control_plant_test SOURCES control_plant_test.cc LIBS tricert_model)
