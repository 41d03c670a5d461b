# Sweeps of DEM runs over a design (docs/sweep.md). The MPI transport is compiled only when an MPI
# was found (RHEO_MPI); otherwise ranks_single.cpp makes every sweep one process.
if(RHEO_MPI AND MPI_CXX_FOUND)
  set(rheo_sweep_ranks ranks_mpi.cpp)
else()
  set(rheo_sweep_ranks ranks_single.cpp)
endif()
rheo_library(sweep STATIC design.cpp space_filling.cpp plan.cpp runner.cpp merge.cpp ranks_env.cpp ${rheo_sweep_ranks})
target_link_libraries(rheo_sweep PUBLIC rheo::core rheo::sim rheo::store nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus Boost::headers Threads::Threads)
if(RHEO_MPI AND MPI_CXX_FOUND)
  target_link_libraries(rheo_sweep PRIVATE MPI::MPI_CXX)
endif()
