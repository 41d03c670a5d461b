# rheo::emulator — Gaussian-process emulators of the DEM trained on a store's runs, and the
# calibration of material parameters against a measured curve through them, and the DEM runs it is
# least sure of (suggest). Never links rheo::sim.
rheo_library(emulator STATIC
  gaussian_process.cpp
  emulator.cpp
  training.cpp
  calibrate.cpp
  suggest.cpp)
target_link_libraries(rheo_emulator PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE rheo::core rheo::store fmt::fmt NLopt::nlopt)
