rheo_add_test(test_plan SOURCES test_plan.cpp LIBS rheo::run)
rheo_add_test(test_dryrun SOURCES test_dryrun.cpp LIBS rheo::auto_operator rheo::run rheo::rig rheo::reduction rheo::store LABEL slow)
rheo_add_test(test_kill_recovery SOURCES test_kill_recovery.cpp LIBS rheo::store rheo::rig fmt::fmt LABEL slow)
rheo_add_test(test_run_faults SOURCES test_run_faults.cpp LIBS rheo::auto_operator rheo::run rheo::rig rheo::store nlohmann_json::nlohmann_json LABEL slow)
add_dependencies(test_kill_recovery rheo)
# A child process for test_exit_hooks: a run of the real engine that ends itself by std::exit,
# std::terminate or std::_Exit mid-run.
add_executable(run_exit_child run_exit_child.cpp)
target_include_directories(run_exit_child PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(run_exit_child PRIVATE rheo_warnings rheo::run rheo::store rheo::profile rheo::daq)
rheo_add_test(test_exit_hooks SOURCES test_exit_hooks.cpp LIBS rheo::rig rheo::profile LABEL slow)
add_dependencies(test_exit_hooks run_exit_child)
rheo_add_test(test_fill_scatter SOURCES test_fill_scatter.cpp LIBS rheo::plant rheo::profile)
rheo_add_test(test_engine_fakes SOURCES test_engine_fakes.cpp LIBS rheo::run rheo::store rheo::profile)
