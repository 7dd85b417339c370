# Episodes and experiments. Two libraries so the results side builds without the robot:
#   apm_results: episode records, the SQLite store, the sweep orchestration, reports (src/results)
#   apm_episode: one whole episode in the internal simulator (src/episode)
find_package(SQLite3 REQUIRED)  # Debian: libsqlite3-dev

# The commit, refreshed at every build (the file is rewritten only when it changes).
set(APM_BUILD_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp)
add_custom_target(apm_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${APM_BUILD_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${APM_BUILD_COMMIT_CPP}
  COMMENT "Recording the source commit")

file(GLOB APM_RESULTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/results/*.cpp)
if(APM_RESULTS_SOURCES)
  add_library(apm_results ${APM_RESULTS_SOURCES} ${APM_BUILD_COMMIT_CPP})
  add_dependencies(apm_results apm_build_commit)
  target_include_directories(apm_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_results PUBLIC apm_sim apm_json nlohmann_json::nlohmann_json Threads::Threads
    PRIVATE SQLite::SQLite3 apm_warnings)
endif()

file(GLOB APM_EPISODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/episode/*.cpp)
if(APM_EPISODE_SOURCES AND TARGET apm_results AND TARGET apm_sim_physics)
  add_library(apm_episode ${APM_EPISODE_SOURCES})
  target_include_directories(apm_episode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_episode PUBLIC apm_results apm_robot apm_sim_physics apm_sim apm_core
    PRIVATE apm_io apm_warnings)
endif()

# apm_vgn_data: VGN's training data made in our simulator (src/vgn_data): workspace scenes,
# random views into the TSDF, grasps labelled by the Bullet judge, .npz shards, the resumable run.
file(GLOB APM_VGN_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/vgn_data/*.cpp)
if(APM_VGN_DATA_SOURCES AND TARGET apm_results AND TARGET apm_sim_physics)
  add_library(apm_vgn_data ${APM_VGN_DATA_SOURCES})
  target_include_directories(apm_vgn_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_vgn_data PUBLIC apm_results apm_sim_physics apm_sim apm_sim_render
    apm_core apm_io Threads::Threads PRIVATE apm_warnings)
endif()

# apm_vgn_eval: the grasp detectors' top grasp per unseen VGN-protocol scene, judged by physics
# (src/vgn_eval).
file(GLOB APM_VGN_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/vgn_eval/*.cpp)
if(APM_VGN_EVAL_SOURCES AND TARGET apm_vgn_data)
  add_library(apm_vgn_eval ${APM_VGN_EVAL_SOURCES})
  target_link_libraries(apm_vgn_eval PUBLIC apm_vgn_data PRIVATE apm_warnings)
endif()
