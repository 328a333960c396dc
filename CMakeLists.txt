cmake_minimum_required(VERSION 3.25)
project(bipedsim VERSION 0.1.0 LANGUAGES CXX)

# Why: one switch per build flavour so the test script can build a plain and a sanitized tree.
option(BIPEDSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BIPEDSIM_WERROR "Treat compiler warnings as errors" OFF)
option(BIPEDSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BIPEDSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BIPEDSIM_FUZZ "Build the libFuzzer targets of the parsers (clang; tests/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(BIPEDSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(BIPEDSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BIPEDSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BIPEDSIM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The whole library carries the fuzzer's coverage and both sanitizers; the fuzz targets link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
find_package(NLopt REQUIRED)  # derivative-free optimizers of the PID auto-tuning (src/analysis/tuning)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # frames of the animation (src/report)
find_package(Threads REQUIRED)  # the run's progress bar watches the log from a thread
find_package(OpenMP REQUIRED)   # sweeps run their variants on every core (src/analysis/sweep)
# Sweeps shared among Open MPI ranks (mpirun); without it a sweep runs in one process.
find_package(MPI COMPONENTS CXX)
option(BIPEDSIM_MPI "Let sweeps share their variants among MPI ranks (mpirun)" ${MPI_CXX_FOUND})
if(BIPEDSIM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# The library: one folder a module (see ../shared/DESIGN.md); headers sit beside sources.
file(GLOB BIPEDSIM_SOURCES CONFIGURE_DEPENDS
  src/model/*.cpp src/dynamics/*.cpp src/control/*.cpp src/contact/*.cpp src/sim/*.cpp
  src/scenario/*.cpp src/analysis/*.cpp src/report/*.cpp)
add_library(bipedsim_lib STATIC ${BIPEDSIM_SOURCES})
set_target_properties(bipedsim_lib PROPERTIES OUTPUT_NAME bipedsim POSITION_INDEPENDENT_CODE ON)
target_include_directories(bipedsim_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(bipedsim_lib PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
  NLopt::nlopt PkgConfig::CAIRO Threads::Threads)
target_link_libraries(bipedsim_lib PUBLIC OpenMP::OpenMP_CXX)
include(cmake/Urdf.cmake)  # urdfdom for `bipedsim import urdf` / `export urdf`
if(BIPEDSIM_MPI)
  target_link_libraries(bipedsim_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(bipedsim_lib PRIVATE BIPEDSIM_HAVE_MPI=1)
endif()

file(GLOB BIPEDSIM_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(bipedsim ${BIPEDSIM_CLI_SOURCES})
target_link_libraries(bipedsim PRIVATE bipedsim_lib CLI11::CLI11)
target_compile_definitions(bipedsim PRIVATE BIPEDSIM_VERSION="${PROJECT_VERSION}"
  BIPEDSIM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")  # the paper's model, the default of `gait`

if(BIPEDSIM_BUILD_TESTS OR BIPEDSIM_BUILD_BENCH)
  find_package(mujoco REQUIRED)
endif()

if(BIPEDSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BIPEDSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The Python module (src/python, docs/python.md). Off in the sanitized tree: an extension built
# with ASan cannot load into an interpreter that was not.
option(BIPEDSIM_PYTHON "Build the Python module bipedsim (pybind11)" ON)
if(BIPEDSIM_PYTHON)
  add_subdirectory(src/python)
endif()
include(cmake/Install.cmake)  # cmake --install, find_package(bipedsim), bipedsim.pc; its tests
if(BIPEDSIM_FUZZ)
  enable_testing()  # here, not only in tests/fuzz: ctest at the tree's top finds them then
  add_subdirectory(tests/fuzz)
endif()
