# Thin mains over library calls. apm_app holds the orchestration the mains share.
file(GLOB APM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(APM_APP_SOURCES)
  add_library(apm_app ${APM_APP_SOURCES})
  target_include_directories(apm_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(apm_app PUBLIC apm_episode apm_results apm_robot apm_sim apm_io apm_core apm_server
    PRIVATE apm_warnings)
  # The resolver's fallbacks: an installed tree's data relative to bin/, and, for executables in
  # the build tree, the source tree (apm/app/data_paths.hpp).
  file(RELATIVE_PATH APM_SHARE_FROM_BIN "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_DATADIR}/actpermoma")
  set_property(SOURCE src/data_paths.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    APM_SHARE_FROM_BIN="${APM_SHARE_FROM_BIN}"
    APM_SOURCE_TREE_DIR="${PROJECT_SOURCE_DIR}"
    APM_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}"
    APM_ROBOT_DATA_DIR="${PROJECT_SOURCE_DIR}/robot/data"
    APM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  add_executable(actpermoma actpermoma_main.cpp)
  target_link_libraries(actpermoma PRIVATE apm_app apm_warnings)
  # Builds (or checks) the TIAGo++ reachability map cache.
  add_executable(apm_reachability_build apm_reachability_build_main.cpp)
  target_link_libraries(apm_reachability_build PRIVATE apm_app apm_robot apm_warnings)
endif()
# actpermoma-ig: rear-side IG of camera views over a saved grid (.npy + JSON), printed as JSON.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/actpermoma_ig_main.cpp)
  add_executable(actpermoma-ig actpermoma_ig_main.cpp)
  target_link_libraries(actpermoma-ig PRIVATE apm_app apm_io apm_core apm_warnings)
endif()
# actpermoma-sweep: Tables I and II as sweeps of simulated episodes into SQLite, and reports.
if(TARGET apm_app AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/actpermoma_sweep_main.cpp)
  add_executable(actpermoma-sweep actpermoma_sweep_main.cpp)
  target_link_libraries(actpermoma-sweep PRIVATE apm_app apm_warnings)
endif()
# actpermoma-server: the planning server.
if(TARGET apm_app)
  add_executable(actpermoma-server actpermoma_server_main.cpp)
  target_link_libraries(actpermoma-server PRIVATE apm_app apm_warnings)
endif()

# actpermoma-vgn-data: VGN's training data labelled in our simulator (docs/vgn_data.md).
if(TARGET apm_vgn_data)
  add_executable(actpermoma-vgn-data actpermoma_vgn_data_main.cpp)
  target_link_libraries(actpermoma-vgn-data PRIVATE apm_vgn_data apm_warnings)
endif()

# actpermoma-vgn-eval: the grasp detectors' top grasps on unseen VGN-protocol scenes, judged by
# the Bullet judge (experiments/src/vgn_eval; vgn_eval_run.hpp).
if(TARGET apm_vgn_eval)
  add_executable(actpermoma-vgn-eval actpermoma_vgn_eval_main.cpp)
  target_link_libraries(actpermoma-vgn-eval PRIVATE apm_vgn_eval apm_warnings)
endif()

# cmake --install: the commands to bin/ (their data go to share/actpermoma from robot/, models/
# (below) and the root CMakeLists; the reachability map is generated, never installed).
foreach(command actpermoma actpermoma-server actpermoma-sweep actpermoma-ig actpermoma-vgn-data
        actpermoma-vgn-eval apm_reachability_build)
  if(TARGET ${command})
    install(TARGETS ${command} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
# The learnt grasp detector's weights (models/vgn/*.vgnw), found under share/actpermoma/models.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/actpermoma/models)
