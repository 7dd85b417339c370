# The algorithm: mapping, information gain, planning, grasps, policies. Eigen (and OpenBLAS's sgemm
# for the learnt detector's network, when present), no I/O.
file(GLOB APM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(apm_core ${APM_CORE_SOURCES})
target_include_directories(apm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apm_core PUBLIC Eigen3::Eigen PRIVATE apm_warnings)

# The VGN network's Blas kernel: Debian's OpenMP build of OpenBLAS (libopenblas-openmp-dev), found
# in its own directory rather than through the libopenblas.so alternative, which may be the serial
# build (races when called from several threads) or the pthread one (starts threads when loaded);
# src/vgn_gemm.cpp says why. Only the OpenMP runtime is linked, without -fopenmp, which would
# also turn on Eigen's own threading.
set(APM_OPENBLAS_OPENMP_DIR ${CMAKE_LIBRARY_ARCHITECTURE}/openblas-openmp)
find_library(APM_OPENBLAS_LIBRARY openblas PATHS /usr/lib/${APM_OPENBLAS_OPENMP_DIR} NO_DEFAULT_PATH)
find_path(APM_OPENBLAS_INCLUDE_DIR cblas.h PATHS /usr/include/${APM_OPENBLAS_OPENMP_DIR} NO_DEFAULT_PATH)
find_package(OpenMP COMPONENTS CXX)
if(APM_OPENBLAS_LIBRARY AND APM_OPENBLAS_INCLUDE_DIR AND OpenMP_CXX_FOUND)
  target_compile_definitions(apm_core PRIVATE APM_VGN_OPENBLAS=1)
  target_include_directories(apm_core SYSTEM PRIVATE ${APM_OPENBLAS_INCLUDE_DIR})
  target_link_libraries(apm_core PRIVATE ${APM_OPENBLAS_LIBRARY} ${OpenMP_CXX_LIBRARIES})
else()
  message(STATUS "OpenBLAS (libopenblas-openmp-dev) not found: no Blas kernel for the VGN network")
endif()
