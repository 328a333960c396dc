# `cmake --install`: the library, its headers, the `bipedsim` executable and the examples, with a
# CMake package (find_package(bipedsim) gives the target bipedsim::bipedsim) and a pkg-config file
# (bipedsim.pc). Consumers write #include <bipedsim/model/model.hpp> (docs/library.md).
# Everything installed is relocatable: the package, the .pc file and the executable find the rest
# of the prefix relative to themselves, so `cmake --install BUILD --prefix ANYWHERE` works.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(BIPEDSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/bipedsim)
set(BIPEDSIM_INSTALL_EXAMPLESDIR ${CMAKE_INSTALL_DATADIR}/bipedsim/examples)

# Headers: <prefix>/include/bipedsim/<layer>/*.hpp. The library's headers include each other by
# layer path ("core/planar.hpp"), so include/bipedsim is on the consumer's include path beside
# include/ (which gives <bipedsim/...>); src/CMakeLists.txt puts both on every layer's interface.
# In the build tree a link build/include/bipedsim -> src gives the same <bipedsim/...> names to
# in-tree users (tests/consumer's in-tree build).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/include/bipedsim SYMBOLIC)
get_property(bipedsim_layers GLOBAL PROPERTY BIPEDSIM_LAYERS)
list(REMOVE_ITEM bipedsim_layers studio mjcf)  # the web server and the MJCF import (libmujoco), like cli: not the library's
list(TRANSFORM bipedsim_layers PREPEND bipedsim_ OUTPUT_VARIABLE bipedsim_layer_targets)

# The installed executable looks for its examples relative to its own folder (src/cli/examples_folder.cpp).
file(RELATIVE_PATH bipedsim_examples_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${BIPEDSIM_INSTALL_EXAMPLESDIR})
file(RELATIVE_PATH bipedsim_studio_page_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_DATADIR}/bipedsim/studio)
target_compile_definitions(bipedsim_cli_settings INTERFACE
  BIPEDSIM_INSTALLED_EXAMPLES_FROM_BIN="${bipedsim_examples_from_bin}"
  BIPEDSIM_INSTALLED_STUDIO_PAGE_FROM_BIN="${bipedsim_studio_page_from_bin}")

# Each layer's archive (libbipedsim_<layer>.a) and bipedsim::bipedsim, which links them all.
install(TARGETS ${bipedsim_layer_targets} bipedsim_all EXPORT bipedsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bipedsim bipedsim-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The library's headers are those of its layers (src/cli and src/python are not the library).
foreach(layer ${bipedsim_layers})
  install(DIRECTORY src/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bipedsim/${layer}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(DIRECTORY examples/ DESTINATION ${BIPEDSIM_INSTALL_EXAMPLESDIR})
# The studio's page as the build assembled it (src/CMakeLists.txt's studio_page).
install(DIRECTORY ${PROJECT_BINARY_DIR}/share/bipedsim/studio/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bipedsim/studio)

# The CMake package. A static library: the consumer links its dependencies too, so the config
# finds each public one (the same calls as CMakeLists.txt).
install(EXPORT bipedsimTargets NAMESPACE bipedsim:: DESTINATION ${BIPEDSIM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/bipedsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bipedsimConfig.cmake
  INSTALL_DESTINATION ${BIPEDSIM_INSTALL_CMAKEDIR}
  PATH_VARS BIPEDSIM_INSTALL_EXAMPLESDIR)
# 0.x: a minor version may change the interface, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bipedsimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bipedsimConfig.cmake
  ${PROJECT_BINARY_DIR}/bipedsimConfigVersion.cmake DESTINATION ${BIPEDSIM_INSTALL_CMAKEDIR})

# The pkg-config file. Only a static library is installed, so the dependencies go in Requires
# and Libs (not .private): `pkg-config --libs bipedsim` links without --static. Debian's
# SUNDIALS and OpenMP have no .pc file: their flags are written in Libs.
set(bipedsim_pc_requires
  "eigen3 >= 3.4, yaml-cpp, fmt, nlohmann_json, nlopt, cairo, urdfdom, tinyxml, console_bridge")
if(BIPEDSIM_MPI)
  string(APPEND bipedsim_pc_requires ", mpi-cxx")
endif()
# SUNDIALS' libraries sit two folders above its CMake package (<libdir>/cmake/sundials).
get_filename_component(sundials_libdir ${SUNDIALS_DIR}/../.. ABSOLUTE)
set(bipedsim_pc_libs "")
set(bipedsim_pc_layer_libs "")
foreach(layer analysis report scenario contact sim control dynamics model io core)
  string(APPEND bipedsim_pc_layer_libs " -lbipedsim_${layer}")
endforeach()
string(STRIP "${bipedsim_pc_layer_libs}" bipedsim_pc_layer_libs)
if(NOT sundials_libdir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
  set(bipedsim_pc_libs " -L${sundials_libdir}")
endif()
foreach(component cvode nvecserial sunlinsoldense sunmatrixdense)
  string(APPEND bipedsim_pc_libs " -lsundials_${component}")
endforeach()
string(STRIP "${bipedsim_pc_libs} ${OpenMP_CXX_FLAGS} ${CMAKE_THREAD_LIBS_INIT}" bipedsim_pc_libs)
file(RELATIVE_PATH bipedsim_pc_prefix_from_pcfiledir ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
  ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" bipedsim_pc_prefix_from_pcfiledir ${bipedsim_pc_prefix_from_pcfiledir})
configure_file(cmake/bipedsim.pc.in ${PROJECT_BINARY_DIR}/bipedsim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/bipedsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Tests of the installed copy (tests/install_test.cmake): install into a folder of the build tree,
# build tests/consumer against it with find_package and with pkg-config, run the installed CLI.
# Off by default in a sanitized tree: its library needs -fsanitize in every consumer's link.
if(BIPEDSIM_SANITIZE)
  set(bipedsim_test_install_default OFF)
else()
  set(bipedsim_test_install_default ON)
endif()
option(BIPEDSIM_TEST_INSTALL "Test cmake --install and a consumer of the installed library"
  ${bipedsim_test_install_default})
if(BIPEDSIM_BUILD_TESTS AND BIPEDSIM_TEST_INSTALL)
  # The same consumer built in the tree: what the installed copy must print byte for byte.
  add_executable(consumer_in_tree tests/consumer/main.cpp)
  target_link_libraries(consumer_in_tree PRIVATE bipedsim::bipedsim)
  set(install_test_dir ${PROJECT_BINARY_DIR}/install-test)
  set(install_test_args -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${install_test_dir} -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
    -DVERSION=${PROJECT_VERSION} -DIN_TREE_CONSUMER=$<TARGET_FILE:consumer_in_tree>
    -DBINDIR=${CMAKE_INSTALL_BINDIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR} -DEXAMPLESDIR=${BIPEDSIM_INSTALL_EXAMPLESDIR})
  foreach(step prefix find_package pkg_config headers cli)
    add_test(NAME Install.${step} COMMAND ${CMAKE_COMMAND} ${install_test_args} -DSTEP=${step}
      -P ${PROJECT_SOURCE_DIR}/tests/install_test.cmake)
  endforeach()
  set_tests_properties(Install.prefix PROPERTIES FIXTURES_SETUP bipedsim_installed)
  set_tests_properties(Install.find_package Install.pkg_config Install.headers Install.cli PROPERTIES
    FIXTURES_REQUIRED bipedsim_installed)
endif()
