# Catch2 v2 (Debian `catch2`). Labels: every test is `fast` unless marked `slow`; `long` tests
# (physics runs of minutes) are excluded from the default suite: ctest -LE long.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(rheo_catch_main STATIC catch_main.cpp)
target_link_libraries(rheo_catch_main PUBLIC Catch2::Catch2)

# rheo_add_test(NAME SOURCES a.cpp b.cpp LIBS rheo::x [LABEL fast|slow|long])
function(rheo_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL fast)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE rheo_catch_main rheo_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE RHEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RHEO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # --warn NoTests: a test whose name no longer matches anything fails instead of passing empty.
  # (A ";" in a TEST_CASE name splits it into two CMake list items that match nothing.)
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(profile)
add_subdirectory(store)
add_subdirectory(forcelog)
add_subdirectory(reduction)
add_subdirectory(report)
add_subdirectory(examples)
add_subdirectory(daq)
add_subdirectory(run)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(live)
add_subdirectory(diagnose)
add_subdirectory(prove)
add_subdirectory(sweep)
