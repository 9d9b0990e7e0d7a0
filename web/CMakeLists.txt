# The browser HMI: TypeScript + Vite (npm), built into web/dist, which dockpilotd serves by
# default (paths/web). Part of ALL, so ./tools/build.sh produces it; rebuilt when a source changes.
find_program(DOCKPILOT_NPM npm)
if(NOT DOCKPILOT_NPM)
  message(WARNING "npm not found: the HMI (web/dist) is not built; run ./tools/bootstrap.sh")
  return()
endif()
file(GLOB_RECURSE DOCKPILOT_HMI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
# The build regenerates src/generated/openapi.ts from the API description first (npm run build),
# so it reruns when the description or a schema it references changes.
file(GLOB DOCKPILOT_HMI_API_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/api/schemas/*.schema.json)
list(APPEND DOCKPILOT_HMI_API_SOURCES ${PROJECT_SOURCE_DIR}/api/openapi.yaml)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/dist/index.html
  COMMAND ${PROJECT_SOURCE_DIR}/tools/build_hmi.sh
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${DOCKPILOT_HMI_SOURCES} ${DOCKPILOT_HMI_API_SOURCES} index.html package.json package-lock.json vite.config.ts
          tsconfig.json ${PROJECT_SOURCE_DIR}/tools/build_hmi.sh
  COMMENT "Building the HMI (web/dist)"
  VERBATIM)
add_custom_target(hmi ALL DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dist/index.html)
