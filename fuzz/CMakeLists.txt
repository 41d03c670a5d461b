# libFuzzer targets (configure with CC=clang CXX=clang++ -DRHEO_FUZZ=ON). Regression inputs live
# in fuzz/regressions/<target>/ and are replayed by ordinary tests as well.
# The code under test is compiled into each target so that libFuzzer's coverage sees it.
function(rheo_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
endfunction()

rheo_fuzz_target(spider8_protocol_fuzz
  SOURCES spider8_protocol_fuzz.cpp ${PROJECT_SOURCE_DIR}/daq/spider8/protocol.cpp
  LIBS fmt::fmt)
rheo_fuzz_target(lenze_codec_fuzz
  SOURCES lenze_codec_fuzz.cpp ${PROJECT_SOURCE_DIR}/daq/lenze/protocol.cpp
  LIBS fmt::fmt)
rheo_fuzz_target(lenze_sim_fuzz
  SOURCES lenze_sim_fuzz.cpp ${PROJECT_SOURCE_DIR}/daq/lenze/protocol.cpp ${PROJECT_SOURCE_DIR}/daq/lenze/codes.cpp
          ${PROJECT_SOURCE_DIR}/daq/lenze/motor_model.cpp ${PROJECT_SOURCE_DIR}/daq/lenze/simulated_device.cpp
  LIBS rheo::core fmt::fmt)
