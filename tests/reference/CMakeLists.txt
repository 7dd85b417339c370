# Slow, obviously correct references that fast paths are checked against in ctest (tests/) and
# timed against in bench/, and the fixed frames both use.
add_library(apm_reference_ig STATIC reference_ig.cpp)
target_include_directories(apm_reference_ig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apm_reference_ig PUBLIC apm_core PRIVATE apm_warnings)

add_library(apm_ig_fixture STATIC ig_fixture.cpp)
target_include_directories(apm_ig_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apm_ig_fixture PUBLIC apm_core PRIVATE apm_sim apm_warnings)
