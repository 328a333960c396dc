find_package(GTest REQUIRED)
include(GoogleTest)

# The layers a test source includes ("dynamics/...", also through the tests' own headers), as
# bipedsim_<layer> targets in OUT: a test links only the layers it uses, so a change to the report
# relinks no test of the dynamics.
function(bipedsim_layers_included source out)
  set(files ${source})
  set(layers "")
  while(files)
    list(POP_FRONT files file)
    file(STRINGS ${file} includes REGEX "^#include \"[a-z_./]+\"")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"([a-z_./]+)\".*" "\\1" included "${line}")
      if(included MATCHES "^([a-z_]+)/")
        list(APPEND layers bipedsim_${CMAKE_MATCH_1})
      elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${included})
        list(APPEND files ${CMAKE_CURRENT_SOURCE_DIR}/${included})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_DUPLICATES layers)
  set(${out} ${layers} PARENT_SCOPE)
endfunction()

# Every tests/<name>_test.cpp is one test program; its cases are discovered by ctest.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  # With the executable's LeakSanitizer suppressions: a test that draws text in-process meets
  # fontconfig's caches as the executable does.
  add_executable(${test_name} ${test_source} ${PROJECT_SOURCE_DIR}/src/cli/sanitizer_suppressions.cpp)
  bipedsim_layers_included(${test_source} test_layers)
  # The layers are read from its includes: an edited test configures again, so that an include
  # added to it links its layer.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${test_source})
  target_link_libraries(${test_name} PRIVATE ${test_layers} mujoco::mujoco GTest::gtest GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    BIPEDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIPEDSIM_EXECUTABLE="$<TARGET_FILE:bipedsim>")
  add_dependencies(${test_name} bipedsim)
  gtest_discover_tests(${test_name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# The C++ controller example (examples/controllers/, docs/controllers.md): built, and run on its
# scenario, which it must finish standing (exit 0).
add_executable(stand_pd ${PROJECT_SOURCE_DIR}/examples/controllers/stand_pd.cpp)
target_link_libraries(stand_pd PRIVATE bipedsim_scenario)
add_test(NAME controller_example_stand_pd
  COMMAND stand_pd ${PROJECT_SOURCE_DIR}/examples/controllers/stand_pd.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/controller_example_stand_pd)

include(${CMAKE_CURRENT_SOURCE_DIR}/guide.cmake)  # docs/guide.md's commands (tests/guide_test.py)
include(${CMAKE_CURRENT_SOURCE_DIR}/browser.cmake)  # the studio page in chromium (tests/browser)

# The layers of src/ (tests/layering/check_layers.py): no include of a layer above or beside a
# file's own, each layer's library links what its files include, and each heavy package (SUNDIALS,
# NLopt, OpenMP, MPI, Cairo, urdfdom, cpp-httplib) is linked by its one layer alone. The second test runs the
# same check on a tree with an upward include and a package linked by the wrong layer, which it
# must name.
get_property(layers GLOBAL PROPERTY BIPEDSIM_LAYERS)
set(layer_links "")
set(package_links "")
foreach(layer ${layers} cli python)
  if(layer STREQUAL "cli")
    # Its sources: the object library both programs share and bipedsim-full's own.
    set(target bipedsim_cli bipedsim-full)
  elseif(layer STREQUAL "python")
    set(target bipedsim_python)
  else()
    set(target bipedsim_${layer})
  endif()
  list(GET target 0 first_target)
  if(NOT TARGET ${first_target})
    continue()
  endif()
  set(linked "")
  foreach(t ${target})
    get_target_property(linked_by_t ${t} LINK_LIBRARIES)
    list(APPEND linked ${linked_by_t})
  endforeach()
  list(FILTER linked EXCLUDE REGEX "^bipedsim_cli")
  list(REMOVE_DUPLICATES linked)
  set(packages ${linked})
  list(FILTER packages EXCLUDE REGEX "^bipedsim_")
  list(JOIN packages " " packages)
  string(APPEND package_links "${layer}: ${packages}\n")
  list(FILTER linked INCLUDE REGEX "^bipedsim_")
  list(TRANSFORM linked REPLACE "^bipedsim_" "")
  list(JOIN linked " " linked)
  string(APPEND layer_links "${layer}: ${linked}\n")
endforeach()
# The packages every test program links, beside the layers' and the interfaces': a heavy package
# must hang under its one layer alone.
foreach(test_source ${TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  get_target_property(linked ${test_name} LINK_LIBRARIES)
  list(FILTER linked EXCLUDE REGEX "^bipedsim_")
  list(JOIN linked " " linked)
  string(APPEND package_links "tests/${test_name}: ${linked}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layer_links.txt "${layer_links}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/package_links.txt "${package_links}")
find_package(Python 3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.IncludesFollowTheLayers
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py
          ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/layer_links.txt
          ${CMAKE_CURRENT_BINARY_DIR}/package_links.txt)
add_test(NAME Layers.AnUpwardIncludeIsNamed
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py
          ${CMAKE_CURRENT_SOURCE_DIR}/layering/upward ${CMAKE_CURRENT_SOURCE_DIR}/layering/upward/links.txt
          ${CMAKE_CURRENT_SOURCE_DIR}/layering/upward/packages.txt)
set_tests_properties(Layers.AnUpwardIncludeIsNamed PROPERTIES PASS_REGULAR_EXPRESSION
  "src/core/upward.hpp:3: core includes \"report/figures.hpp\", but report is not below core[^\n]*\ncontact links SUNDIALS::\\.\\.\\., which only the layer sim may link\nlayers: 2 problem")
# Functions of one job, files of one topic (tests/layering/check_sizes.py): no file of src/ over
# 800 lines, no function over 100.
add_test(NAME Sizes.FilesAndFunctions
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_sizes.py
          ${PROJECT_SOURCE_DIR}/src)
add_test(NAME Sizes.ALongFunctionIsNamed
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_sizes.py
          ${CMAKE_CURRENT_SOURCE_DIR}/layering/oversized)
set_tests_properties(Sizes.ALongFunctionIsNamed PROPERTIES PASS_REGULAR_EXPRESSION
  "src/core/long_function.cpp:3: a function of 102 lines, over 100\nsizes: 1 problem")
