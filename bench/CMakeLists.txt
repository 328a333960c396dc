find_package(benchmark REQUIRED)

# Every bench/<name>.cpp is one program, run by hand (never by ctest); its topic files, when it
# has them, are bench/<name>/*.cpp (included as "<name>/...").
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(bench_source ${BENCH_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  file(GLOB bench_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${bench_name}/*.cpp)
  add_executable(${bench_name} ${bench_source} ${bench_parts})
  target_include_directories(${bench_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${bench_name} PRIVATE bipedsim_all mujoco::mujoco benchmark::benchmark)
  target_compile_definitions(${bench_name} PRIVATE BIPEDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# walk_bench also times `bipedsim run` as typed: the program itself.
target_compile_definitions(walk_bench PRIVATE BIPEDSIM_EXECUTABLE="$<TARGET_FILE:bipedsim>")
add_dependencies(walk_bench bipedsim)
target_link_libraries(studio_bench PRIVATE bipedsim_studio)  # the studio's server, in-process
