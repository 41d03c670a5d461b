# rheo::daq — transports, device protocols (pure codecs), drivers, and the simulated devices.
# Each subfolder adds its own sources to the one rheo_daq target.
rheo_library(daq STATIC amplifier.cpp)
target_link_libraries(rheo_daq PUBLIC rheo::core rheo::profile Boost::system Threads::Threads fmt::fmt)
add_subdirectory(transport)
add_subdirectory(spider8)
add_subdirectory(lenze)
