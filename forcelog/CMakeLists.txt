rheo_library(forcelog STATIC read.cpp write.cpp columns.cpp pipelined_sink.cpp)
target_link_libraries(rheo_forcelog PUBLIC rheo::core PUBLIC Threads::Threads PRIVATE rheo::profile)
