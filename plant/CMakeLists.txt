# rheo::plant — stated physical models of the rig for simulation: the powder bed and the seal,
# and the concealed effects a dry run can add (plant/effects/, one file each, listed in effects.def).
file(GLOB rheo_plant_effects CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/effects/*.cpp)
rheo_library(plant STATIC bed_model.cpp rig_plant.cpp effect_registry.cpp ${rheo_plant_effects})
target_link_libraries(rheo_plant PUBLIC rheo::profile PRIVATE rheo::reduction rheo::core fmt::fmt)
