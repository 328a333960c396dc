# A project that uses an installed bipedsim, as docs/library.md shows:
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<bipedsim's prefix>
cmake_minimum_required(VERSION 3.25)
project(bipedsim_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(bipedsim 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bipedsim::bipedsim)
