# The internal simulator. Two targets so that only the renderer links OSMesa:
#   apm_sim_render: primitive meshes and the offscreen depth camera (src/render)
#   apm_sim:        scenes, their JSON form and collision checks, the simulated robot (src/scene)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)  # Mesa ships no CMake config for OSMesa
find_package(fcl 0.7 REQUIRED)

file(GLOB APM_SIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp)
add_library(apm_sim_render ${APM_SIM_RENDER_SOURCES})
target_include_directories(apm_sim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_sim_render PUBLIC apm_core PRIVATE PkgConfig::OSMESA apm_warnings)

file(GLOB APM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.cpp)
add_library(apm_sim ${APM_SIM_SOURCES})
target_include_directories(apm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_sim PUBLIC apm_sim_render apm_core nlohmann_json::nlohmann_json
  PRIVATE fcl apm_warnings)
