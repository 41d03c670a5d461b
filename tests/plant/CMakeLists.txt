rheo_add_test(test_effects SOURCES test_effects.cpp LIBS rheo::plant rheo::profile rheo::reduction)
