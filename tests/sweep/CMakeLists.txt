rheo_add_test(test_sweep SOURCES design_test.cpp space_filling_test.cpp plan_test.cpp merge_test.cpp runner_test.cpp
  LIBS rheo::sweep rheo::store rheo::sim nlohmann_json::nlohmann_json)
