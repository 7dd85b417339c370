# The planning server: HTTP (Boost.Beast) routing, limits, static files, the REST API.
find_package(Boost 1.74 REQUIRED COMPONENTS system)  # Debian: libboost-system1.74-dev; Beast is header-only
find_package(SQLite3 REQUIRED)  # Debian: libsqlite3-dev; the server's database
file(GLOB APM_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_server ${APM_SERVER_SOURCES})
target_include_directories(apm_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_server PUBLIC apm_json nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Boost::system SQLite::SQLite3 apm_warnings)
