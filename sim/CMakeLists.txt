# The internal simulator: scenes, offscreen depth rendering, the simulated robot.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)  # Mesa ships no CMake config for OSMesa
find_package(fcl 0.7 REQUIRED)

file(GLOB APM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_sim ${APM_SIM_SOURCES})
target_include_directories(apm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_sim PUBLIC apm_core nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OSMESA fcl Threads::Threads apm_warnings)
