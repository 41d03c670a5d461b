target_sources(rheo_daq PRIVATE
  assumptions.cpp
  protocol.cpp
  capabilities.cpp
  signal_source.cpp
  simulated_device.cpp
  device_server.cpp
  driver.cpp
  amplifier.cpp)
