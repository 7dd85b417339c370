# The planning server: HTTP (Boost.Beast) routing, limits, static files, the REST API.
find_package(Boost 1.74 REQUIRED COMPONENTS system)  # Debian: libboost-system1.74-dev; Beast is header-only
find_package(SQLite3 REQUIRED)  # Debian: libsqlite3-dev; the server's database
file(GLOB APM_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# schema/*.schema.json compiled in: the OpenAPI and AsyncAPI documents embed them, so they and
# the UI's types (web/) come from the same files.
file(GLOB APM_SHARED_SCHEMAS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schema/*.schema.json)
set(APM_EMBEDDED_SCHEMAS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_schemas_text.cpp)
add_custom_command(OUTPUT ${APM_EMBEDDED_SCHEMAS}
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${PROJECT_SOURCE_DIR}/schema -DOUT=${APM_EMBEDDED_SCHEMAS}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${APM_SHARED_SCHEMAS} ${PROJECT_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding schema/*.schema.json in the server"
  VERBATIM)
add_library(apm_server ${APM_SERVER_SOURCES} ${APM_EMBEDDED_SCHEMAS})
target_include_directories(apm_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(apm_server PUBLIC apm_json nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Boost::system SQLite::SQLite3 apm_warnings)
