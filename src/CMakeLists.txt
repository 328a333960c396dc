# The library's layers, bottom to top: one folder of src/ a layer, one static library
# bipedsim_<folder> a layer, linked only to the layers and packages its sources use. A layer may
# include only the layers below it that it names here (tests/layering_test.py reads every
# #include "folder/..." against the same order, docs/layers.md says why):
#
#   core       planar algebra, InputError, reading input files, XML text
#   io         CSV, JSON, atomic files, external programs, the gnuplot writer   (core)
#   model      robots: the model file, MJCF, URDF                               (core io)
#   dynamics   kinematics, RNEA, ABA, CRBA                                      (model)
#   mjcf       MJCF import through libmujoco's parser                           (model)
#   control    PID laws, joint servos, trajectories, controllers, ZMP preview   (dynamics)
#   sim        state, System, integrators, the run loop                         (core io)
#   contact    the PID ground and friction                                      (control sim)
#   scenario   a run of a robot: scenario files, the robot system, the runner   (contact sim)
#   analysis   tuning, gaits, optimization, sweeps, passive walkers             (scenario)
#   report     figures, animation, the HTML report                              (scenario)
#   studio     the local web server: the page and its JSON API                  (analysis report)
#   cli, python: the command line (an executable; it registers the studio's command) and the
#              Python module, on top.
#
# Packages are PUBLIC only where a layer's headers include them.

# bipedsim_layer(NAME [PUBLIC targets...] [PRIVATE targets...]): the library of src/NAME.
function(bipedsim_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 layer "" "" "PUBLIC;PRIVATE")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(bipedsim_${name} STATIC ${sources})
  set_target_properties(bipedsim_${name} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON)
  # Headers include each other by layer path ("core/planar.hpp"); consumers of the installed
  # copy write <bipedsim/core/planar.hpp> (cmake/Install.cmake).
  target_include_directories(bipedsim_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bipedsim>)
  # The headers are C++20 (std::span, std::stop_token, ...): so is whoever includes them.
  target_compile_features(bipedsim_${name} PUBLIC cxx_std_20)
  target_link_libraries(bipedsim_${name} PUBLIC ${layer_PUBLIC} PRIVATE ${layer_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY BIPEDSIM_LAYERS ${name})
endfunction()

include(GNUInstallDirs)
bipedsim_layer(core PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp)
bipedsim_layer(io PUBLIC bipedsim_core nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
bipedsim_layer(model PUBLIC bipedsim_core PRIVATE bipedsim_io PkgConfig::URDFDOM)
bipedsim_layer(dynamics PUBLIC bipedsim_model)
# MJCF import through MuJoCo's own parser (src/mjcf, docs/mjcf.md): only the command line links it.
bipedsim_layer(mjcf PUBLIC bipedsim_model PRIVATE bipedsim_core mujoco::mujoco)
bipedsim_layer(control PUBLIC bipedsim_dynamics)
bipedsim_layer(sim PUBLIC bipedsim_core PRIVATE bipedsim_io
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)
bipedsim_layer(contact PUBLIC bipedsim_control bipedsim_sim)
bipedsim_layer(scenario PUBLIC bipedsim_contact bipedsim_sim bipedsim_io)
bipedsim_layer(analysis PUBLIC bipedsim_scenario PRIVATE NLopt::nlopt OpenMP::OpenMP_CXX)
if(BIPEDSIM_MPI)
  target_link_libraries(bipedsim_analysis PRIVATE MPI::MPI_CXX)
  set_source_files_properties(analysis/sweep_ranks.cpp PROPERTIES
    COMPILE_DEFINITIONS BIPEDSIM_HAVE_MPI=1)
endif()
bipedsim_layer(report PUBLIC bipedsim_scenario PkgConfig::CAIRO PRIVATE Threads::Threads)
# cpp-httplib is PUBLIC: studio/server.hpp holds an httplib::Server.
bipedsim_layer(studio PUBLIC bipedsim_analysis bipedsim_report PkgConfig::HTTPLIB Threads::Threads)

# bipedsim::bipedsim: every layer, one name for users (installed as the package's target).
add_library(bipedsim_all INTERFACE)
set_target_properties(bipedsim_all PROPERTIES EXPORT_NAME bipedsim)
target_link_libraries(bipedsim_all INTERFACE bipedsim_analysis bipedsim_report)
add_library(bipedsim::bipedsim ALIAS bipedsim_all)

# The command line, two programs (src/cli/forwarded_command.hpp): bipedsim-full runs every
# command; bipedsim, what users type, links neither the studio's web server (cpp-httplib, TLS)
# nor MuJoCo and hands the two commands that need them, `studio` and `import mjcf`, to
# bipedsim-full beside it, so that the others start without loading those libraries. The other
# sources of src/cli are compiled once for both.
set(cli_full_only ${CMAKE_CURRENT_SOURCE_DIR}/cli/studio_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/mjcf_commands.cpp)
set(cli_main ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM cli_sources ${cli_full_only} ${cli_main})
add_library(bipedsim_cli_settings INTERFACE)
target_compile_definitions(bipedsim_cli_settings INTERFACE BIPEDSIM_VERSION="${PROJECT_VERSION}"
  BIPEDSIM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"  # the paper's model, the default of `gait`
  BIPEDSIM_STUDIO_PAGE_DIR="${PROJECT_BINARY_DIR}/share/bipedsim/studio")
add_library(bipedsim_cli OBJECT ${cli_sources})
target_link_libraries(bipedsim_cli PUBLIC bipedsim_analysis bipedsim_report CLI11::CLI11
  bipedsim_cli_settings)
add_executable(bipedsim-full ${cli_main} ${cli_full_only})
target_compile_definitions(bipedsim-full PRIVATE BIPEDSIM_FULL_CLI=1)
target_link_libraries(bipedsim-full PRIVATE bipedsim_cli bipedsim_studio bipedsim_mjcf)
add_executable(bipedsim ${cli_main})
target_link_libraries(bipedsim PRIVATE bipedsim_cli)
add_dependencies(bipedsim bipedsim-full)
# At the build tree's top (build/bipedsim), where the README's commands and docs run it.
set_target_properties(bipedsim bipedsim-full PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The studio's page (docs/studio.md): src/studio/page and uPlot's files (node_modules, from
# `npm ci` in scripts/install_deps.sh) copied whole into build/share/bipedsim/studio at every
# build, where `bipedsim studio` reads them when it starts.
set(studio_page_out ${PROJECT_BINARY_DIR}/share/bipedsim/studio)
set(uplot_dist ${PROJECT_SOURCE_DIR}/node_modules/uplot/dist)
if(EXISTS ${uplot_dist}/uPlot.esm.js)
  set(copy_uplot COMMAND ${CMAKE_COMMAND} -E copy ${uplot_dist}/uPlot.esm.js
    ${uplot_dist}/uPlot.min.css ${PROJECT_SOURCE_DIR}/node_modules/uplot/LICENSE
    ${studio_page_out}/vendor/)
else()
  message(WARNING "uPlot is not installed (${uplot_dist}): the studio's page will have no "
    "charts. Run `npm ci` in ${PROJECT_SOURCE_DIR} (scripts/install_deps.sh does).")
  set(copy_uplot)
endif()
add_custom_target(studio_page ALL
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${studio_page_out}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/studio/page ${studio_page_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${studio_page_out}/vendor
  ${copy_uplot}
  COMMENT "The studio's page -> ${studio_page_out}" VERBATIM)
add_dependencies(bipedsim studio_page)

# The Python module (src/python, docs/python.md). Off in the sanitized tree: an extension built
# with ASan cannot load into an interpreter that was not.
option(BIPEDSIM_PYTHON "Build the Python module bipedsim (pybind11)" ON)
if(BIPEDSIM_PYTHON)
  add_subdirectory(python)
endif()
