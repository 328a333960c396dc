find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/<name>_test.cpp is one test program; its cases are discovered by ctest.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE bipedsim_lib mujoco::mujoco GTest::gtest GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    BIPEDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIPEDSIM_EXECUTABLE="$<TARGET_FILE:bipedsim>")
  add_dependencies(${test_name} bipedsim)
  gtest_discover_tests(${test_name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/guide.cmake)  # docs/guide.md's commands (tests/guide_test.py)
