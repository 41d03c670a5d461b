rheo_library(sim STATIC
  contact_law.cpp
  contact_parts.cpp
  contact_registry.cpp
  moist_parts.cpp
  compare.cpp
  curve.cpp
  dem_system.cpp
  figure.cpp
  lammps_input.cpp
  material.cpp
  neighbour_grid.cpp
  particle_parts.cpp
  material_file.cpp
  config_options.cpp
  measurement.cpp
  particles.cpp
  shear_cell.cpp
  steady_state.cpp
  block_average.cpp)
target_link_libraries(rheo_sim PUBLIC rheo::core PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(rheo_sim PUBLIC nlohmann_json::nlohmann_json)
