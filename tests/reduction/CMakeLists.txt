rheo_add_test(test_reduction
  SOURCES test_equations.cpp test_statistics.cpp test_steady_state.cpp test_tare.cpp test_segments.cpp test_reduce.cpp test_stream.cpp test_visits.cpp
  LIBS rheo::reduction rheo::examples)
