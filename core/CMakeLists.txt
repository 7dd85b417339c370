# The algorithm: mapping, information gain, planning, grasps, policies. Eigen only, no I/O.
file(GLOB APM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_core ${APM_CORE_SOURCES})
target_include_directories(apm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_core PUBLIC Eigen3::Eigen PRIVATE apm_warnings)
