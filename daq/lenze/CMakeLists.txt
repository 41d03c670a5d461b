target_sources(rheo_daq PRIVATE
  protocol.cpp
  codes.cpp
  motor_model.cpp
  simulated_device.cpp
  device_server.cpp
  driver.cpp
  safety.cpp
  drive.cpp)
