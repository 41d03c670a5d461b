# rheo::prove — concealed-effect cases made apart from the diagnosis (never links or includes its
# candidate models), with their truth kept separate, and the blind scoring of diagnoses.
rheo_library(prove STATIC curve.cpp recording.cpp case.cpp score.cpp)
target_link_libraries(rheo_prove PUBLIC rheo::forcelog rheo::profile nlohmann_json::nlohmann_json
  PRIVATE rheo::core rheo::reduction rheo::plant Eigen3::Eigen)
