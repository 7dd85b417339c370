# Episodes and experiments (issue 5). Two libraries so the results side builds without the robot:
#   apm_results: episode records, the SQLite store, the sweep orchestration, reports (src/results)
#   apm_episode: one whole episode in the internal simulator (src/episode)
find_package(SQLite3 REQUIRED)  # Debian: libsqlite3-dev

file(GLOB APM_RESULTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/results/*.cpp)
if(APM_RESULTS_SOURCES)
  add_library(apm_results ${APM_RESULTS_SOURCES})
  target_include_directories(apm_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_results PUBLIC apm_sim nlohmann_json::nlohmann_json Threads::Threads
    PRIVATE SQLite::SQLite3 apm_warnings)
endif()

file(GLOB APM_EPISODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/episode/*.cpp)
if(APM_EPISODE_SOURCES AND TARGET apm_results AND TARGET apm_sim_physics)
  add_library(apm_episode ${APM_EPISODE_SOURCES})
  target_include_directories(apm_episode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_episode PUBLIC apm_results apm_robot apm_sim_physics apm_sim apm_core
    PRIVATE apm_io apm_warnings)
endif()
