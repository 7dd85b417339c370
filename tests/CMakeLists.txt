include(GoogleTest)
# One test binary per source folder: every test_*.cpp in tests/<folder> goes into apm_tests_<name>.
# The arguments after the folder are the libraries; LABEL <label> labels its tests (ctest -L).
function(apm_test_suite name folder)
  cmake_parse_arguments(PARSE_ARGV 2 SUITE "" "LABEL" "")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target apm_tests_${name})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${SUITE_UNPARSED_ARGUMENTS} GTest::gtest_main apm_warnings)
  target_compile_definitions(${target} PRIVATE APM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    APM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels)
  if(SUITE_LABEL)
    set(labels LABELS ${SUITE_LABEL})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${labels})
endfunction()

# Helpers several suites share (no test_*.cpp: not a suite of its own). The JSON Schema checker
# reads the schema files of the source tree.
add_library(apm_test_support STATIC support/json_schema_check.cpp)
target_link_libraries(apm_test_support PUBLIC nlohmann_json::nlohmann_json PRIVATE apm_warnings)
target_compile_definitions(apm_test_support PUBLIC APM_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schema")

apm_test_suite(json json apm_json apm_test_support)
apm_test_suite(core core apm_core)
apm_test_suite(io io apm_io apm_core)
apm_test_suite(sim_render sim/render apm_sim_render apm_core)
apm_test_suite(sim_scene sim/scene apm_sim apm_core)
apm_test_suite(mapping mapping apm_sim apm_core apm_reference_ig apm_ig_fixture)   # core mapping vs rendered frames
if(TARGET apm_robot)
  apm_test_suite(robot robot apm_robot apm_core)
endif()
if(TARGET apm_app)
  apm_test_suite(apps apps apm_app apm_test_support)
  if(TARGET apm_tests_apps AND TARGET actpermoma-server)
    add_dependencies(apm_tests_apps actpermoma-server apm_reachability_build)
    target_compile_definitions(apm_tests_apps PRIVATE
      APM_SERVER_BINARY="$<TARGET_FILE:actpermoma-server>"
      APM_REACHABILITY_BUILD_BINARY="$<TARGET_FILE:apm_reachability_build>")
  endif()
  add_subdirectory(install)  # cmake --install into a temporary prefix, run from elsewhere
endif()
if(TARGET apm_sim_physics)
  apm_test_suite(sim_physics sim/physics apm_sim_physics apm_sim apm_core)
endif()
if(TARGET apm_results)
  apm_test_suite(experiments experiments apm_results)
endif()
if(TARGET apm_episode)
  apm_test_suite(episode episode apm_episode)
endif()
if(TARGET apm_vgn_data)
  apm_test_suite(vgn_data vgn_data apm_vgn_data)
endif()
if(TARGET apm_vgn_eval)
  apm_test_suite(vgn_eval vgn_eval apm_vgn_eval)
endif()
if(TARGET apm_server)
  find_package(Boost 1.74 REQUIRED COMPONENTS system)
  find_package(SQLite3 REQUIRED)
  apm_test_suite(server server LABEL server apm_server Boost::system SQLite::SQLite3)
  # The bounded load-and-fault run on loopback (ctest -L reliability); it prints the figures
  # README's Reliability section quotes.
  apm_test_suite(reliability reliability LABEL reliability apm_server Boost::system SQLite::SQLite3)
endif()

# The trainer of the learnt detector's weights (scripts/vgn, Debian's python3-torch): its folded
# forward pass equals VGN's network, augmentation moves grasps with the scene, a tiny training run
# reduces its loss, resumes and repeats bit for bit.
find_program(APM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(APM_PYTHON3)
  add_test(NAME vgn_trainer COMMAND ${APM_PYTHON3} -m unittest -v test_train_vgn
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/vgn)
  set_tests_properties(vgn_trainer PROPERTIES TIMEOUT 600 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
  # The evaluation's side/top tables and the quality calibration read what they claim.
  add_test(NAME vgn_tables COMMAND ${APM_PYTHON3} -m unittest -v test_vgn_tables
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/vgn)
  set_tests_properties(vgn_tables PROPERTIES TIMEOUT 300 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endif()

# The API contract (tests/api_contract): the served OpenAPI and AsyncAPI documents against the
# official specs' schemas, and every operation's real answers and a real WebSocket session's
# messages against the documents, with jsonschema (Debian's python3-jsonschema).
if(APM_PYTHON3 AND TARGET actpermoma-server AND TARGET apm_reachability_build)
  add_test(NAME python_api_contract
           COMMAND ${APM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/api_contract/test_api_contract.py
                   --server $<TARGET_FILE:actpermoma-server>
                   --reachability-build $<TARGET_FILE:apm_reachability_build>)
  set_tests_properties(python_api_contract PROPERTIES LABELS server TIMEOUT 900
                       ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endif()
