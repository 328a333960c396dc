# The user guide (docs/guide.md) run as a student would: tests/guide_test.py writes its files
# into an empty folder, runs its commands with this tree's bipedsim, and checks the output and
# the figures the guide quotes. Only Python's standard library is needed; Debian's python3
# first, since on a developer's machine `python3` may be a shim without it.
if(EXISTS /usr/bin/python3)
  set(BIPEDSIM_GUIDE_PYTHON /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(BIPEDSIM_GUIDE_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME Guide.EveryCommandWorksAndEveryFigureHolds
  COMMAND ${BIPEDSIM_GUIDE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/guide_test.py
    --bipedsim $<TARGET_FILE:bipedsim> --guide ${PROJECT_SOURCE_DIR}/docs/guide.md)
# About 10 s of CPU in the release tree (two cores: the sweep and the optimizer use both); the
# sanitized tree runs the same commands about ten times slower, hence the timeout.
set_tests_properties(Guide.EveryCommandWorksAndEveryFigureHolds PROPERTIES
  TIMEOUT 900 LABELS "guide")
