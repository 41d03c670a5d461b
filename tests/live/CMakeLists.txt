rheo_add_test(test_live SOURCES test_live_feed.cpp test_messages.cpp test_terminal_view.cpp test_web_view.cpp test_synthetic_run.cpp
  test_run_feed.cpp
  LIBS rheo::live nlohmann_json::nlohmann_json)

if("slow" IN_LIST RHEO_TEST_LABELS)
  # The page in a real browser. Not through catch_discover_tests: without /usr/bin/chromium the
  # program exits 77, which ctest reports as skipped, never as passed.
  add_executable(test_live_page test_live_page.cpp)
  target_include_directories(test_live_page PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_live_page PRIVATE rheo_warnings rheo::live fmt::fmt)
  target_compile_definitions(test_live_page PRIVATE RHEO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME live_page_in_chromium COMMAND test_live_page)
  set_tests_properties(live_page_in_chromium PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 120)

  # The page of a real dry run (engine, drivers, simulated rig, RunFeed) in the same browser.
  add_executable(test_dryrun_page test_dryrun_page.cpp)
  target_include_directories(test_dryrun_page PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_dryrun_page PRIVATE rheo_warnings rheo::live rheo::auto_operator rheo::run rheo::rig fmt::fmt)
  target_compile_definitions(test_dryrun_page PRIVATE RHEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RHEO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME dryrun_page_in_chromium COMMAND test_dryrun_page)
  set_tests_properties(dryrun_page_in_chromium PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 180)
endif()
