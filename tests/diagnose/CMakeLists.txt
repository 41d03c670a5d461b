rheo_add_test(test_diagnose
  SOURCES test_baseline.cpp test_model.cpp test_diagnose_visits.cpp
  LIBS rheo::diagnose)
