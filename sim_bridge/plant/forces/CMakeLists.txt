# plant_forces: drag (flat-plate panels or Sentman) and SRP per facet, cannonball forms.
add_library(plant_forces STATIC forces.cpp)
target_include_directories(plant_forces PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(plant_forces PUBLIC plant_spacecraft_geometry free_molecular_drag Eigen3::Eigen)
pixelrig_warnings(plant_forces)

pixelrig_plant_test(plant_forces_test SOURCES test/forces_test.cpp LIBS plant_forces)
