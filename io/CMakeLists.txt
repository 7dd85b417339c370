# File formats at the edges: PLY meshes, NumPy grids, PNG images, JSON configs.
find_package(ZLIB REQUIRED)  # PNG's deflate stream
file(GLOB APM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_io ${APM_IO_SOURCES})
target_include_directories(apm_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_io PUBLIC apm_core apm_json nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB apm_warnings)
