# `cmake --install` of this build into a temporary prefix, and the installed commands run from an
# unrelated folder (install_tree_test.sh); with a small map of its own when the source tree has none.
if(TARGET actpermoma)
  add_test(NAME install_tree
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_tree_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/cache/reachability_tiago_dual.bin)
  set_tests_properties(install_tree PROPERTIES TIMEOUT 180)
endif()
