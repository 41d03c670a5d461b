# rheo::diagnose — where recordings and the simulation part, and which left-out physics explains it.
# Pure computation on visits and curves; never links rheo::daq or rheo::sim.
rheo_library(diagnose STATIC
  baseline.cpp
  candidates_bulk.cpp
  candidates_instrument.cpp
  candidates_particle.cpp
  data.cpp
  diagnose.cpp
  fit.cpp
  json.cpp
  locate.cpp
  model.cpp
  registry.cpp
  tares.cpp)
target_link_libraries(rheo_diagnose PUBLIC rheo::reduction nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt NLopt::nlopt Eigen3::Eigen Boost::headers)
