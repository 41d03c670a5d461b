# rheo::reduction — pure computation on force logs in memory. Never links rheo::daq.
rheo_library(reduction STATIC equations.cpp segments.cpp statistics.cpp steady_state.cpp tare.cpp reduce.cpp stream.cpp visits.cpp)
target_link_libraries(rheo_reduction PUBLIC rheo::profile rheo::forcelog PRIVATE fmt::fmt Boost::headers)
