find_package(benchmark REQUIRED)
# bench_mapping: the mapping pipeline stages (render, TSDF, navigation map), Open3D side by side.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_mapping.cpp)
  add_executable(bench_mapping bench_mapping.cpp)
  target_link_libraries(bench_mapping PRIVATE apm_sim apm_core benchmark::benchmark apm_warnings)
  if(APM_BENCH_OPEN3D)
    find_package(Open3D REQUIRED)
    target_link_libraries(bench_mapping PRIVATE Open3D::Open3D)
    target_compile_definitions(bench_mapping PRIVATE APM_HAVE_OPEN3D=1)
  endif()
endif()
# bench_robot: IK, OMPL planning, reachability queries and map generation.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_robot.cpp AND TARGET apm_robot)
  add_executable(bench_robot bench_robot.cpp)
  target_link_libraries(bench_robot PRIVATE apm_robot apm_core benchmark::benchmark apm_warnings)
endif()
# bench_planner: planning-step stages (IG ray casting vs a per-ray reference, A*, grasp detection).
file(GLOB APM_BENCH_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planner/*.cpp)
if(APM_BENCH_PLANNER_SOURCES)
  add_executable(bench_planner ${APM_BENCH_PLANNER_SOURCES})
  target_include_directories(bench_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/planner)
  target_link_libraries(bench_planner PRIVATE apm_sim apm_core apm_io apm_reference_ig apm_ig_fixture
    benchmark::benchmark apm_warnings)
  target_compile_definitions(bench_planner PRIVATE APM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # weights
  if(TARGET apm_robot)  # the executability check in the planning step
    target_link_libraries(bench_planner PRIVATE apm_robot)
    target_compile_definitions(bench_planner PRIVATE APM_BENCH_WITH_ROBOT)
  endif()
endif()
# bench_server: REST latency under load and WebSocket step delivery to many subscribers (loopback).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_server.cpp AND TARGET apm_server)
  find_package(Boost 1.74 REQUIRED COMPONENTS system)  # the load clients use Beast
  add_executable(bench_server bench_server.cpp)
  target_include_directories(bench_server PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)  # ws_client.hpp
  target_link_libraries(bench_server PRIVATE apm_server Boost::system benchmark::benchmark apm_warnings)
endif()
# bench_render: the server's offscreen renders of an episode step (OSMesa), per view.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_render.cpp AND TARGET apm_app)
  add_executable(bench_render bench_render.cpp)
  target_link_libraries(bench_render PRIVATE apm_app benchmark::benchmark apm_warnings)
endif()
# bench_server_memory: resident memory of the real server running episodes (a child process).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_server_memory.cpp AND TARGET actpermoma-server)
  find_package(Boost 1.74 REQUIRED COMPONENTS system)
  add_executable(bench_server_memory bench_server_memory.cpp)
  add_dependencies(bench_server_memory actpermoma-server)
  target_link_libraries(bench_server_memory PRIVATE Boost::system nlohmann_json::nlohmann_json apm_warnings)
  target_compile_definitions(bench_server_memory PRIVATE APM_SERVER_BINARY="$<TARGET_FILE:actpermoma-server>")
endif()
# bench_vgn: VGN's grasp network, one forward pass (and detection) on 1 and 2 threads.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_vgn.cpp)
  add_executable(bench_vgn bench_vgn.cpp)
  target_link_libraries(bench_vgn PRIVATE apm_core benchmark::benchmark apm_warnings)
endif()
