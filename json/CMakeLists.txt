# The one strict JSON reader (JsonError, parse, FieldReader) that io, sim, experiments and the
# server read outside input with. nlohmann-json and Eigen only: nothing of ours.
file(GLOB APM_JSON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_json ${APM_JSON_SOURCES})
target_include_directories(apm_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_json PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE apm_warnings)
