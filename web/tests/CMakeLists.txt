# Each web/tests/e2e/<name>.test.mjs is one ctest test (web_e2e_<name>): node's test runner with
# playwright-core, a real actpermoma-server from this build and Debian's chromium, headless.
# Screenshots go to ${CMAKE_BINARY_DIR}/web-test-artifacts/.
set(APM_CHROMIUM /usr/bin/chromium CACHE FILEPATH "the chromium the browser tests drive (never downloaded)")
if(NOT EXISTS ${APM_CHROMIUM})
  message(WARNING "${APM_CHROMIUM} not found: the web_e2e tests will fail (apt-get install chromium)")
endif()
file(GLOB APM_WEB_E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.test.mjs)
foreach(test_file ${APM_WEB_E2E_TESTS})
  get_filename_component(test_name ${test_file} NAME_WE)
  add_test(NAME web_e2e_${test_name} COMMAND ${APM_NODE} --test ${test_file})
  set_tests_properties(web_e2e_${test_name} PROPERTIES
    ENVIRONMENT "APM_BUILD_DIR=${CMAKE_BINARY_DIR};APM_CHROMIUM=${APM_CHROMIUM}"
    LABELS web_e2e
    TIMEOUT 300
    RESOURCE_LOCK apm_browser)  # one browser at a time on 2 cores
endforeach()
