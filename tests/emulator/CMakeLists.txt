rheo_add_test(emulator_gaussian_process_test SOURCES gaussian_process_test.cpp LIBS rheo::emulator)
rheo_add_test(emulator_calibration_test SOURCES calibration_test.cpp LIBS rheo::emulator)
# About a minute on a loaded machine (120 calibrations with Metropolis chains): the release suite only.
rheo_add_test(emulator_calibration_dem_test SOURCES calibration_dem_test.cpp LIBS rheo::emulator LABEL slow)
