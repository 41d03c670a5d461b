target_sources(rheo_daq PRIVATE
  protocol.cpp
  codes.cpp
  motor_model.cpp
  simulator.cpp
  sim_server.cpp
  driver.cpp
  safety.cpp
  drive.cpp)
