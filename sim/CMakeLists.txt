rheo_library(sim STATIC
  contact_law.cpp
  contact_parts.cpp
  contact_registry.cpp
  moist_parts.cpp
  compare.cpp
  curve.cpp
  dem_system.cpp
  simd.cpp
  figure.cpp
  lammps_input.cpp
  material.cpp
  neighbour_grid.cpp
  particle_parts.cpp
  material_file.cpp
  config_options.cpp
  measurement.cpp
  momentum_balance.cpp
  particles.cpp
  shear_cell.cpp
  shear_walls.cpp
  steady_state.cpp
  block_average.cpp)
target_link_libraries(rheo_sim PUBLIC rheo::core PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(rheo_sim PUBLIC nlohmann_json::nlohmann_json)
# No errno from sqrt, and no floating-point traps assumed (none is ever enabled): the contact
# kernel's square roots and selects become plain instructions that the compiler vectorises.
# Neither changes a computed value (IEEE arithmetic, round to nearest, as before).
# -ffp-contract=off: no a*b+c fused into one rounding. The contact kernel is also compiled for
# AVX2 and AVX-512F and picked at run time (DemOptions::simd); AVX-512F has FMA, and GCC's C++
# default (fast) fuses there, so results would depend on the CPU (tests/sim/fused_law_test.cpp
# fails then). Off, every CPU computes the same bits as the x86-64 baseline, which has no FMA.
target_compile_options(rheo_sim PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
