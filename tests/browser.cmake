# The studio's page in a real browser (tests/browser/*_test.mjs, docs/studio.md): node (Debian's
# nodejs, 18 on Debian 12) runs playwright-core from `npm ci` (package.json), which drives
# Debian's chromium headless. One test a file, Browser.<Name> for <name>_test.mjs; screenshots
# go to build/tests/browser_artifacts. In the release tree only: the studio's C++ tests run
# under the sanitizers, and a sanitized server would only slow the page down.
# Without node or playwright-core the tests are still registered and fail saying what is missing,
# so a suite cannot pass by leaving them out.
if(BIPEDSIM_SANITIZE)
  return()
endif()
find_program(NODE_EXECUTABLE node)
file(GLOB browser_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*_test.mjs)
foreach(browser_test ${browser_tests})
  get_filename_component(name ${browser_test} NAME_WE)
  string(REGEX REPLACE "_test$" "" name ${name})
  string(REGEX REPLACE "(^|_)([a-z])" "\\2" camel ${name})  # walk_page -> walkpage
  string(SUBSTRING ${camel} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${camel} 1 -1 rest)
  set(test_name Browser.${first}${rest})
  if(NODE_EXECUTABLE AND EXISTS ${PROJECT_SOURCE_DIR}/node_modules/playwright-core/package.json)
    add_test(NAME ${test_name}
      COMMAND ${NODE_EXECUTABLE} ${browser_test} --bipedsim $<TARGET_FILE:bipedsim>
              --artifacts ${CMAKE_CURRENT_BINARY_DIR}/browser_artifacts
              --source ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME ${test_name} COMMAND ${CMAKE_COMMAND} -E echo
      "no node or no node_modules/playwright-core: apt-get install nodejs npm, then npm ci in ${PROJECT_SOURCE_DIR}")
    set_tests_properties(${test_name} PROPERTIES FAIL_REGULAR_EXPRESSION "no node")
  endif()
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 300 LABELS browser)
endforeach()
