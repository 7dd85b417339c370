# Fuzz targets: one LLVMFuzzerTestOneInput per file. With APM_BUILD_FUZZ (clang) each is a
# libFuzzer executable (scripts/fuzz runs them); otherwise each is linked with replay_main.cpp
# and replays its seed corpus and its regressions as a test (label fuzz), so every input that
# once crashed stays checked by the normal build.
find_package(Boost 1.74 REQUIRED COMPONENTS system)

set(APM_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(APM_FUZZ_REGRESSIONS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/regressions)

# apm_fuzz_target(<name> <libraries...> [SOURCES <more .cpp>]): fuzz/<name>.cpp over those
# libraries.
function(apm_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 FUZZ "" "" "SOURCES")
  add_executable(${name} ${name}.cpp ${FUZZ_SOURCES})
  target_link_libraries(${name} PRIVATE ${FUZZ_UNPARSED_ARGUMENTS} apm_warnings)
  if(APM_BUILD_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE replay_main.cpp)
    add_test(NAME fuzz_replay_${name}
      COMMAND ${name} ${APM_FUZZ_CORPUS_DIR}/${name} ${APM_FUZZ_REGRESSIONS_DIR}/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

apm_fuzz_target(fuzz_http_request apm_server Boost::system)
# The server tests' fake backends serve the API's routes.
target_include_directories(fuzz_http_request PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
apm_fuzz_target(fuzz_json_readers apm_io apm_server SOURCES json_readers.cpp)
apm_fuzz_target(fuzz_ws_message apm_server)
apm_fuzz_target(fuzz_scene_json apm_sim)
if(TARGET apm_robot)
  apm_fuzz_target(fuzz_urdf apm_robot)
  apm_fuzz_target(fuzz_reachability_map apm_robot)
  # Writes the corpus files the code makes (write_seeds.cpp); not a test.
  add_executable(apm_fuzz_write_seeds write_seeds.cpp json_readers.cpp)
  target_link_libraries(apm_fuzz_write_seeds PRIVATE apm_io apm_server apm_sim apm_robot apm_warnings)
endif()
