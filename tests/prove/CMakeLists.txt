rheo_add_test(test_prove
  SOURCES test_effects.cpp test_cases.cpp test_score.cpp
  LIBS rheo::prove rheo::reduction rheo::forcelog rheo::profile)
