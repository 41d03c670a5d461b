add_executable(rheo
  main.cpp
  cmd_profile.cpp
  cmd_reduce.cpp
  cmd_store.cpp
  cmd_run.cpp
  cmd_spider8.cpp
  cmd_lenze.cpp
  cmd_serve_spider8.cpp
  cmd_serve_lenze.cpp
  cmd_simulate.cpp
  cmd_live_demo.cpp
  cmd_diagnose.cpp
  diagnose_curves.cpp
  emulator_curve.cpp
  cmd_prove.cpp
  cmd_emulator.cpp
  cmd_calibrate.cpp
  cmd_sweep.cpp
  dem_confirmation.cpp)
target_include_directories(rheo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rheo PRIVATE rheo_warnings rheo::core rheo::profile rheo::store rheo::forcelog
  rheo::reduction rheo::diagnose rheo::report rheo::daq rheo::sim rheo::run rheo::auto_operator rheo::rig CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_link_libraries(rheo PRIVATE rheo::live rheo::prove rheo::emulator rheo::sweep)
install(TARGETS rheo RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/hw-profiles/ DESTINATION share/rheo/hw-profiles)
# `rheo prove make` defaults to the bundled simulated curve of the source tree.
set_property(SOURCE cmd_prove.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  RHEO_BUNDLED_CURVE="${PROJECT_SOURCE_DIR}/examples/dem-opalinski-2016-14pct.json")
