# Tests of the installed copy (cmake/Install.cmake registers them as Install.<STEP>):
#   prefix        cmake --install the build tree into WORK_DIR/prefix; the files are there and
#                 none but the executable names the source or build tree
#   find_package  tests/consumer built with find_package(bipedsim) against the prefix
#   pkg_config    tests/consumer/main.cpp compiled with `pkg-config --cflags --libs bipedsim`
#   headers       every installed header, included from the prefix, compiles (pkg-config flags)
#   cli           the installed bipedsim, moved to another folder: --version, run, gait
# Each consumer must print what the same main.cpp built in the tree prints, byte for byte, and
# figures that the physics fixes (check_consumer_output).
# cmake -DSTEP=... -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -DGENERATOR=...
#       -DVERSION=... -DIN_TREE_CONSUMER=... -DLIBDIR=... -DBINDIR=... -DINCLUDEDIR=...
#       -DEXAMPLESDIR=... -P install_test.cmake
cmake_minimum_required(VERSION 3.25)

set(prefix ${WORK_DIR}/prefix)
set(examples ${prefix}/${EXAMPLESDIR})

# Runs a command; stops the test with its output unless it exits 0. Its stdout goes to OUT_VAR.
function(run_checked out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
    ${run_checked_options})
  if(NOT code EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${code}): ${command}\n${out}\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# Fails unless `text` matches `regex`, naming `what`.
function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected to match '${regex}', got:\n${text}")
  endif()
endfunction()

# Fails unless `low` <= `value` <= `high`, naming `what` and why the bounds are what they are.
function(expect_between value low high what)
  if(value LESS low OR value GREATER high)
    message(FATAL_ERROR "${what} = ${value}, expected in [${low}, ${high}]")
  endif()
endfunction()

# The consumer's output against the in-tree build's and against the physics of the paper's biped.
function(check_consumer_output consumer)
  run_checked(installed_out ${consumer} ${examples}/models/paper_biped.yaml
    ${examples}/scenarios/paper_stand.yaml)
  run_checked(in_tree_out ${IN_TREE_CONSUMER} ${SOURCE_DIR}/examples/models/paper_biped.yaml
    ${SOURCE_DIR}/examples/scenarios/paper_stand.yaml)
  message(STATUS "${consumer} prints:\n${installed_out}")
  if(NOT installed_out STREQUAL in_tree_out)
    message(FATAL_ERROR "the installed library printed\n${installed_out}\nthe in-tree one\n${in_tree_out}")
  endif()
  # The paper's biped: 9 coordinates (floating base x, z, pitch and six joints), 37 kg.
  expect_match("${installed_out}" "model paper_biped: 9 coordinates, 6 actuated joints, 37 kg"
    "model line")
  # The floating base's translations move the whole robot: their diagonal of M is the total mass
  # (9 decimals: the sum of 7 masses in doubles is exact to ~1e-14 kg).
  expect_match("${installed_out}"
    "M\\[x_hip\\]\\[x_hip\\] = 37\\.000000000 kg, M\\[z_hip\\]\\[z_hip\\] = 37\\.000000000 kg"
    "mass matrix")
  # With no torque and no contact every body falls at g together: qdd = (0, -9.81, 0, ...) to
  # the printed 9 decimals (the articulated-body recursion rounds at ~1e-14).
  expect_match("${installed_out}"
    "free fall: qdd = \\[-?0\\.000000000, -9\\.810000000(, -?0\\.000000000)+\\]" "free fall")
  # After 1 s of the stand the robot rests on its soles: at its standing height 0.85 m, since
  # the ground's integral term (Ki = 11e6) undoes the sinking under the weight, to 0.1 mm; and
  # the ground carries its weight, 37 kg * 9.81 = 362.97 N, to 0.1 % (what is left of the
  # landing's sway at 1 s; measured 0.3 um and 4e-6).
  string(REGEX MATCH "stand: completed true, t = 1 s, z_hip = ([0-9.e-]+) m, ground force ([0-9.e-]+) N"
    stand_line "${installed_out}")
  if(NOT stand_line)
    message(FATAL_ERROR "no completed 1 s stand in:\n${installed_out}")
  endif()
  expect_between(${CMAKE_MATCH_1} 0.8499 0.8501 "standing z_hip (m)")
  expect_between(${CMAKE_MATCH_2} 362.61 363.33 "ground force on the standing robot (N)")
endfunction()

if(STEP STREQUAL "prefix")
  file(REMOVE_RECURSE ${WORK_DIR})
  run_checked(out ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(file ${BINDIR}/bipedsim ${LIBDIR}/libbipedsim_core.a ${LIBDIR}/libbipedsim_analysis.a ${LIBDIR}/libbipedsim_report.a
      ${INCLUDEDIR}/bipedsim/model/model.hpp ${INCLUDEDIR}/bipedsim/core/planar.hpp
      ${INCLUDEDIR}/bipedsim/scenario/runner.hpp ${INCLUDEDIR}/bipedsim/control/pid.hpp
      ${LIBDIR}/cmake/bipedsim/bipedsimConfig.cmake
      ${LIBDIR}/cmake/bipedsim/bipedsimConfigVersion.cmake
      ${LIBDIR}/cmake/bipedsim/bipedsimTargets.cmake ${LIBDIR}/pkgconfig/bipedsim.pc
      ${EXAMPLESDIR}/models/paper_biped.yaml ${EXAMPLESDIR}/scenarios/paper_stand.yaml)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "cmake --install did not install ${file} under ${prefix}")
    endif()
  endforeach()
  if(EXISTS ${prefix}/${INCLUDEDIR}/bipedsim/cli)
    message(FATAL_ERROR "the command line's headers (src/cli) are not the library's: installed")
  endif()
  # Nothing installed may lean on the trees it came from; only the executable keeps the source
  # tree's examples as its last fallback (src/cli/examples_folder.cpp).
  file(GLOB_RECURSE installed_files ${prefix}/*)
  foreach(file ${installed_files})
    if(file MATCHES "^${prefix}/${BINDIR}/")
      continue()
    endif()
    file(STRINGS ${file} lines)
    foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
      string(FIND "${lines}" "${tree}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${file} names the tree ${tree}")
      endif()
    endforeach()
  endforeach()
  list(LENGTH installed_files count)
  message(STATUS "installed ${count} files under ${prefix}")

elseif(STEP STREQUAL "find_package")
  set(build ${WORK_DIR}/find_package)
  file(REMOVE_RECURSE ${build})
  run_checked(out ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${build} -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
  # The package came from the prefix, not from somewhere else on the machine.
  file(STRINGS ${build}/CMakeCache.txt found REGEX "^bipedsim_DIR:")
  expect_match("${found}" "=${prefix}/${LIBDIR}/cmake/bipedsim$" "bipedsim_DIR")
  run_checked(out ${CMAKE_COMMAND} --build ${build})
  check_consumer_output(${build}/consumer)

elseif(STEP STREQUAL "pkg_config")
  set(build ${WORK_DIR}/pkg_config)
  file(REMOVE_RECURSE ${build})
  file(MAKE_DIRECTORY ${build})
  set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
  run_checked(flags pkg-config --cflags --libs bipedsim)
  run_checked(examplesdir pkg-config --variable=examplesdir bipedsim)
  string(STRIP "${examplesdir}" examplesdir)
  file(REAL_PATH ${examplesdir} examplesdir)
  file(REAL_PATH ${examples} expected)
  if(NOT examplesdir STREQUAL expected)
    message(FATAL_ERROR "pkg-config --variable=examplesdir gives ${examplesdir}, not ${expected}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run_checked(out ${CXX} -std=c++20 -O2 ${SOURCE_DIR}/tests/consumer/main.cpp ${flags}
    -o ${build}/consumer)
  check_consumer_output(${build}/consumer)

elseif(STEP STREQUAL "headers")
  # One file including every installed header: each finds what it includes in the prefix (a
  # header that includes one the install leaves out, such as src/cli's, fails here).
  set(build ${WORK_DIR}/headers)
  file(REMOVE_RECURSE ${build})
  file(GLOB_RECURSE headers RELATIVE ${prefix}/${INCLUDEDIR} ${prefix}/${INCLUDEDIR}/bipedsim/*.hpp)
  list(SORT headers)
  set(text "")
  foreach(header ${headers})
    string(APPEND text "#include <${header}>\n")
  endforeach()
  file(WRITE ${build}/all_headers.cpp "${text}")
  set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
  run_checked(flags pkg-config --cflags bipedsim)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run_checked(out ${CXX} -std=c++20 -Wall -Wextra -Wpedantic -Werror -fsyntax-only ${flags}
    ${build}/all_headers.cpp)
  list(LENGTH headers count)
  message(STATUS "${count} installed headers compile")

elseif(STEP STREQUAL "cli")
  # The prefix moved elsewhere, run from a folder with no examples/: what it finds is its own.
  set(moved ${WORK_DIR}/moved)
  set(cli ${WORK_DIR}/cli)
  file(REMOVE_RECURSE ${moved} ${cli})
  file(MAKE_DIRECTORY ${cli})
  file(COPY ${prefix}/ DESTINATION ${moved})
  set(bipedsim ${moved}/${BINDIR}/bipedsim)
  set(run_checked_options WORKING_DIRECTORY ${cli})
  run_checked(version ${bipedsim} --version)
  expect_match("${version}" "^bipedsim ${VERSION}\n$" "bipedsim --version")
  run_checked(out ${bipedsim} run ${moved}/${EXAMPLESDIR}/scenarios/paper_stand.yaml
    --out ${cli}/stand --no-report --set duration_s=1)
  file(READ ${cli}/stand/summary.json summary)
  string(JSON completed GET "${summary}" completed)
  string(JSON fell GET "${summary}" fell)
  if(NOT completed OR fell)
    message(FATAL_ERROR "the installed paper_stand: completed ${completed}, fell ${fell}\n${out}")
  endif()
  # `gait` without --model plans on the paper's biped: the moved prefix's copy, which the
  # scenario it writes names.
  run_checked(out ${bipedsim} gait -o ${cli}/gait)
  file(STRINGS ${cli}/gait/gait.yaml model_line REGEX "^model: ")  # named after its folder
  expect_match("${model_line}" "^model: (.*/)?moved/${EXAMPLESDIR}/models/paper_biped.yaml$"
    "the model of the walk bipedsim gait wrote")
  message(STATUS "installed bipedsim: ${version}${out}")

else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()
