# The simulated plant (Simbody): keel_sim_plant, and its tests.
add_library(keel_sim_plant STATIC src/plant.cpp src/robot_presets.cpp)
target_include_directories(keel_sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(keel_sim_plant PUBLIC keel_simbody_ref)
target_compile_definitions(keel_sim_plant PRIVATE KEEL_MODELS_DIR="${KEEL_MODELS_DIR}")
# The plant's armature and joint order come from the controller's generated models.
foreach(robot g1 tron1)
  if(TARGET keel_${robot})
    target_link_libraries(keel_sim_plant PRIVATE keel_${robot})
  endif()
endforeach()

keel_add_gtest(keel_sim_plant_test
  SOURCES test/plant_drop_test.cpp
  LIBS keel_sim_plant
  LABELS sim)
