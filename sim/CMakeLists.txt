# The internal simulator. Separate targets so that only the renderer links OSMesa and only the
# grasp judge links Bullet:
#   apm_sim_render:  primitive meshes and the offscreen depth camera (src/render)
#   apm_sim:         scenes, their JSON form and collision checks, the simulated robot (src/scene)
#   apm_sim_physics: the physics grasp judge on Bullet (src/physics, below)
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
target_link_libraries(apm_sim PUBLIC apm_sim_render apm_core apm_json nlohmann_json::nlohmann_json
  PRIVATE fcl apm_warnings)

# apm_sim_physics: the Bullet grasp judge (src/physics). Double-precision Bullet, as PyBullet is
# built, when the distribution ships it (Debian: the -float64 libraries). Debian's BulletConfig
# lists relative paths and BulletInverseDynamics, which the package does not ship, so the three
# libraries the judge needs are located here instead of using BULLET_LIBRARIES.
find_package(Bullet QUIET CONFIG CONFIGS BulletConfig-float64.cmake)
if(NOT Bullet_FOUND)
  find_package(Bullet REQUIRED)
endif()
set(APM_BULLET_SUFFIX "")
if(BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  set(APM_BULLET_SUFFIX "-float64")
endif()
set(APM_BULLET_INCLUDE_DIRS "")
foreach(dir IN LISTS BULLET_INCLUDE_DIRS)
  if(NOT IS_ABSOLUTE "${dir}")
    set(dir "${BULLET_ROOT_DIR}/${dir}")
  endif()
  list(APPEND APM_BULLET_INCLUDE_DIRS "${dir}")
endforeach()
set(APM_BULLET_LIBRARIES "")
foreach(lib BulletDynamics BulletCollision LinearMath)  # dependents first for static linking
  find_library(APM_BULLET_${lib}${APM_BULLET_SUFFIX} NAMES ${lib}${APM_BULLET_SUFFIX}
    HINTS "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}" REQUIRED)
  list(APPEND APM_BULLET_LIBRARIES "${APM_BULLET_${lib}${APM_BULLET_SUFFIX}}")
endforeach()

file(GLOB APM_SIM_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/physics/*.cpp)
add_library(apm_sim_physics ${APM_SIM_PHYSICS_SOURCES})
target_include_directories(apm_sim_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(apm_sim_physics SYSTEM PRIVATE ${APM_BULLET_INCLUDE_DIRS})
target_compile_definitions(apm_sim_physics PRIVATE ${BULLET_DEFINITIONS})  # must match the libs
target_link_libraries(apm_sim_physics PUBLIC apm_sim apm_core
  PRIVATE ${APM_BULLET_LIBRARIES} fcl apm_warnings)
