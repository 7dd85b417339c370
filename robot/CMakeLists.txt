# The TIAGo++ model: kinematics, reachability map, arm motion planning.
# URDF parsing uses tinyxml2 (Debian: libtinyxml2-dev); arm planning OMPL (libompl-dev) and
# collision checking FCL (libfcl-dev).
find_package(tinyxml2 REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
file(GLOB APM_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(APM_ROBOT_SOURCES)
  add_library(apm_robot ${APM_ROBOT_SOURCES})
  target_include_directories(apm_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_robot PUBLIC apm_core Threads::Threads
    PRIVATE apm_warnings tinyxml2::tinyxml2 fcl ${OMPL_LIBRARIES})
  # SYSTEM: keep the warning flags off third-party headers.
  target_include_directories(apm_robot SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  # The shipped URDF is found without installation (TiagoModel::defaultUrdfPath).
  target_compile_definitions(apm_robot PRIVATE APM_ROBOT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()
# The robot description (URDF and whatever it refers to) for an installed tree.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/actpermoma/robot)
