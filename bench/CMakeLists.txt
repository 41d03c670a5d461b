# Benchmarks: performance figures come from here, never from timed tests. bench/README.md lists
# each bench, its command and where its figures are.

add_executable(reduction_throughput reduction_throughput.cpp)
target_link_libraries(reduction_throughput PRIVATE rheo_warnings rheo::reduction rheo::forcelog rheo::profile CLI11::CLI11 fmt::fmt)

add_executable(lenze_poll lenze_poll.cpp)
target_link_libraries(lenze_poll PRIVATE rheo_warnings rheo::daq CLI11::CLI11 fmt::fmt)

add_executable(dem_lammps_report dem/lammps_report.cpp)
target_link_libraries(dem_lammps_report PRIVATE rheo_warnings rheo::sim CLI11::CLI11 fmt::fmt)

add_executable(spider8_throughput spider8_throughput.cpp)
target_link_libraries(spider8_throughput PRIVATE rheo_warnings rheo::daq CLI11::CLI11 fmt::fmt)

add_executable(emulator_prediction_speed emulator/prediction_speed.cpp)
target_link_libraries(emulator_prediction_speed PRIVATE rheo_warnings rheo::emulator CLI11::CLI11 fmt::fmt)
