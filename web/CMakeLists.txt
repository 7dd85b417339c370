# The browser UI: web/scripts/build.mjs type-checks against schema/ and bundles src/ (with
# three.js) into ${CMAKE_BINARY_DIR}/web, which the server serves and cmake --install copies.
# The npm packages come from scripts/setup-deps (npm ci); the build itself reads no network.
find_program(APM_NODE node)
if(NOT APM_NODE)
  message(FATAL_ERROR "node not found: run scripts/setup-deps (or configure with -DAPM_BUILD_WEB=OFF)")
endif()
execute_process(COMMAND ${APM_NODE} -p "process.versions.node.split('.')[0]"
                OUTPUT_VARIABLE APM_NODE_MAJOR OUTPUT_STRIP_TRAILING_WHITESPACE)
if(APM_NODE_MAJOR LESS 18)
  message(FATAL_ERROR "${APM_NODE} is node ${APM_NODE_MAJOR}; web/ needs 18 or newer")
endif()
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/esbuild)
  message(FATAL_ERROR "web/node_modules is missing: run scripts/setup-deps (it runs npm ci in web/)")
endif()

set(APM_WEB_OUT ${CMAKE_BINARY_DIR}/web)
file(GLOB_RECURSE APM_WEB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.ts ${CMAKE_CURRENT_SOURCE_DIR}/src/*.html
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.css ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*.mjs
     ${PROJECT_SOURCE_DIR}/schema/*.json)
list(FILTER APM_WEB_SOURCES EXCLUDE REGEX "/src/generated/")
add_custom_command(
  OUTPUT ${APM_WEB_OUT}/app.js ${APM_WEB_OUT}/index.html
  COMMAND ${APM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build.mjs --outdir ${APM_WEB_OUT}
  DEPENDS ${APM_WEB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/tsconfig.json
  COMMENT "Building the browser UI into ${APM_WEB_OUT}"
  VERBATIM)
add_custom_target(apm_web ALL DEPENDS ${APM_WEB_OUT}/app.js)

install(DIRECTORY ${APM_WEB_OUT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/actpermoma/web)

# End-to-end tests: the real server and Debian's chromium, driven by playwright-core.
if(APM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
