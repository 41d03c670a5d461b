rheo_library(forcelog STATIC read.cpp write.cpp columns.cpp)
target_link_libraries(rheo_forcelog PUBLIC rheo::core PRIVATE rheo::profile Threads::Threads)
