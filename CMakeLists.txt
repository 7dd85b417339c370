cmake_minimum_required(VERSION 3.25)
# C is enabled because several Debian CMake configs (VTK via PCL/Open3D, MPI) probe the C compiler.
project(actpermoma VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(APM_BUILD_BENCH "Build the benchmarks" ON)
option(APM_BENCH_OPEN3D "Compare against Open3D's UniformTSDFVolume in bench/" ON)
# Memory and undefined-behaviour checks for the whole tree (scripts/sanitize builds with clang-14).
option(APM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(APM_SANITIZE)
  # No recovery: a report fails the test that caused it instead of scrolling past.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (fuzz/, clang only): every library carries the coverage the fuzzers steer by.
option(APM_BUILD_FUZZ "Build the libFuzzer targets (clang-14); without it fuzz/ replays its corpora as tests" OFF)
if(APM_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
    message(FATAL_ERROR "APM_BUILD_FUZZ needs clang 14 or newer (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings on for our own targets only (third-party headers are included as SYSTEM).
add_library(apm_warnings INTERFACE)
target_compile_options(apm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

# Install layout (bin/, share/actpermoma/) used by the install() rules and the data resolver.
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(json)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(robot)
add_subdirectory(experiments)
add_subdirectory(server)
add_subdirectory(apps)
if(APM_BUILD_TESTS OR APM_BUILD_BENCH)
  add_subdirectory(tests/reference)
endif()

# The browser UI, bundled into ${CMAKE_BINARY_DIR}/web by npm's toolchain (web/CMakeLists.txt).
option(APM_BUILD_WEB "Build the browser UI (needs node >= 18 and scripts/setup-deps' npm packages)" ON)
if(APM_BUILD_TESTS)
  enable_testing()  # before web/, whose tests/ adds the browser tests
endif()
if(APM_BUILD_WEB)
  # Its CMake files go to web-cmake/, so that web/ holds only what the server serves.
  add_subdirectory(web ${CMAKE_BINARY_DIR}/web-cmake)
endif()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(APM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(APM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(APM_BUILD_TESTS OR APM_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
