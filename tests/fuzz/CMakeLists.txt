# libFuzzer targets of the input parsers (docs/fuzzing.md). Built only in a
# clang tree configured with -DBIPEDSIM_FUZZ=ON (scripts/test.sh makes build-fuzz), where the whole
# library carries libFuzzer's coverage instrumentation and AddressSanitizer + UBSan.
set(BIPEDSIM_FUZZ_SECONDS 45 CACHE STRING "Seconds each fuzz target runs in its ctest test")

# Seed corpora: the examples and the test data (good and bad files); dictionaries of the formats'
# keys so mutations reach past the first unknown-key check.
set(seeds_model ${PROJECT_SOURCE_DIR}/examples/models ${PROJECT_SOURCE_DIR}/tests/data/models)
set(seeds_scenario ${PROJECT_SOURCE_DIR}/examples/scenarios ${PROJECT_SOURCE_DIR}/tests/data/scenarios)
set(seeds_trajectory ${PROJECT_SOURCE_DIR}/tests/data/trajectories/good
  ${PROJECT_SOURCE_DIR}/tests/data/trajectories/bad ${PROJECT_SOURCE_DIR}/examples/scenarios)
set(seeds_set ${CMAKE_CURRENT_SOURCE_DIR}/seeds/set)
# The examples exported by `bipedsim export urdf`, and the URDF test files (a ROS-style leg, bad
# axes and joints, broken XML).
set(seeds_urdf ${CMAKE_CURRENT_SOURCE_DIR}/seeds/urdf ${PROJECT_SOURCE_DIR}/tests/data/urdf)
# Requests to the studio: a tune, a run, a path with '..', a foreign PUT.
set(seeds_studio_request ${CMAKE_CURRENT_SOURCE_DIR}/seeds/studio_request)

add_custom_target(fuzz_targets)
foreach(target model scenario trajectory set urdf studio_request)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE bipedsim_all)
  if(target STREQUAL "studio_request")
    target_link_libraries(fuzz_${target} PRIVATE bipedsim_studio)  # not part of bipedsim_all
  endif()
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE
    BIPEDSIM_FUZZ_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
  add_dependencies(fuzz_targets fuzz_${target})

  # Every input that once crashed a target, run once (tests/fuzz/regressions/<target>/). Its own
  # work folder: run_fuzzer.sh empties the folder it is given, and ctest -j runs both tests at once.
  add_test(NAME FuzzRegressions.${target}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${target}>
      regressions ${CMAKE_CURRENT_BINARY_DIR}/work/${target}_regressions
      ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target} ${seeds_${target}})
  # Fuzzing for a bounded time from the seeds; a crash, hang (> 10 s an input), leak, sanitizer
  # report or more than 2.5 GB fails the test and leaves the input in work/<target>/artifacts/.
  add_test(NAME Fuzz.${target}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${target}>
      ${BIPEDSIM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}/work/${target}
      ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict ${seeds_${target}})
  set_tests_properties(Fuzz.${target} PROPERTIES TIMEOUT 600)
endforeach()
