# rheo::run — test plans as data, and the run engine that executes them on a rig.
rheo_library(run STATIC plan.cpp events.cpp recorder.cpp engine.cpp)
target_link_libraries(rheo_run PUBLIC rheo::profile rheo::store rheo::daq nlohmann_json::nlohmann_json
  PRIVATE rheo::reduction tomlplusplus::tomlplusplus fmt::fmt)
# rheo::auto_operator — the simulated operator at the simulated rig (rheo dryrun and the run tests);
# apart from rheo::run so that the engine does not depend on the simulated rig.
rheo_library(auto_operator STATIC auto_operator.cpp)
target_link_libraries(rheo_auto_operator PUBLIC rheo::run rheo::rig)
