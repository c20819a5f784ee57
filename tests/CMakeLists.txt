include(GoogleTest)

# Test-only support code (tests/support/): reading videos back, the Lagrangian references,
# fixtures. Nothing under plugins/ may use it.
add_library(gymsim_test_support STATIC support/png_reader.cc support/video_reader.cc)
target_link_libraries(gymsim_test_support PUBLIC gymsim_plugins PRIVATE PkgConfig::FFMPEG PNG::PNG gymsim_warnings)

# scripts/tolerance-audit.sh: every numeric assertion logs its measured error and its bound
option(GYMSIM_TOLERANCE_AUDIT "log each test assertion's measured value and bound" OFF)
set(audit_flags "")
if(GYMSIM_TOLERANCE_AUDIT)
  set(audit_flags -include ${CMAKE_CURRENT_SOURCE_DIR}/support/tolerance_audit.h)
endif()

# One executable per test file; each test knows where the models and gymsim are.
function(gymsim_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE gymsim_test_support GTest::gtest_main gymsim_warnings)
  target_compile_options(${name} PRIVATE ${audit_flags})
  target_compile_definitions(${name} PRIVATE GYMSIM_MODELS_DIR="${GYMSIM_MODELS_DIR}"
                                             GYMSIM_EXE="$<TARGET_FILE:gymsim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED source_tree)
endfunction()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  gymsim_test(${name})
endforeach()
# the python3 gymsim plot runs, for the interpreters the plot tests wrap around it
target_compile_definitions(plot_reliability_test PRIVATE GYMSIM_PYTHON="${GYMSIM_PYTHON3}")
# --version prints the project's version
target_compile_definitions(bad_input_cli_test PRIVATE GYMSIM_VERSION="${PROJECT_VERSION}")

# the installed interface (plugins/embed/include/gymsim/embed.h) linked as a program links it: libgymsim alone
add_executable(embed_test embed/embed_test.cc)
target_link_libraries(embed_test PRIVATE gymsim::gymsim nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(embed_test PRIVATE ${audit_flags})
target_include_directories(embed_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)  # doc_figures.h
target_compile_definitions(embed_test PRIVATE GYMSIM_MODELS_DIR="${GYMSIM_MODELS_DIR}"
                                              GYMSIM_EXE="$<TARGET_FILE:gymsim>"
                                              GYMSIM_VERSION="${PROJECT_VERSION}")
gtest_discover_tests(embed_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# cmake --install into a temporary prefix, examples/embed built and run against it
add_test(NAME Install.TheExampleBuildsAndRunsAgainstTheInstalledPackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.TheExampleBuildsAndRunsAgainstTheInstalledPackage PROPERTIES TIMEOUT 600)

# sweeps across 2 MPI ranks against one process (needs OpenMPI's mpiexec)
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME Sweep.MpiTwoRanksMatchOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh $<TARGET_FILE:gymsim> ${MPIEXEC_EXECUTABLE}
                   ${GYMSIM_MODELS_DIR})
  set_tests_properties(Sweep.MpiTwoRanksMatchOneProcess PROPERTIES TIMEOUT 300)
endif()

# The house rules on the source tree (include order, cycles, flags, function size, comments).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layout.HouseRules
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.py ${PROJECT_SOURCE_DIR}
                 ${GYMSIM_PLUGIN_FOLDERS})
# controllers/ cannot see MuJoCo: a controllers/ source including it stops at the #error
add_test(NAME Layout.ControllersCannotIncludeMuJoCo
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target gymsim_controllers_mujoco_probe)
set_tests_properties(Layout.ControllersCannotIncludeMuJoCo PROPERTIES
                     PASS_REGULAR_EXPRESSION "controllers/ is Eigen only" RUN_SERIAL TRUE)
# every figure the README and docs state in more than one place agrees with docs/figures.md
add_test(NAME Docs.FiguresAgree COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py
                                        ${PROJECT_SOURCE_DIR})
# every C++ source formatted with the repository's .clang-format
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME Layout.ClangFormat
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/format_test.cmake)

# The Python module (pytest), with the python3 it is built for (Debian's)
if(TARGET _gymsim)
  # pip install of a copy of the checkout into a venv, checked from outside it (RUN_SERIAL: it
  # asks this build tree for the module, up to date by then)
  add_test(NAME Python.PipInstallsThePackage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${GYMSIM_PYTHON_EXE})
  set_tests_properties(Python.PipInstallsThePackage PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  add_test(NAME Python.Module
           COMMAND ${GYMSIM_PYTHON_EXE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 600 ENVIRONMENT
                       "PYTHONPATH=${GYMSIM_PYTHON_DIR};GYMSIM=${CMAKE_BINARY_DIR}/tools/gymsim;PYTHONDONTWRITEBYTECODE=1")
endif()

# Issue 24's targets on a few random robots per class, the defaults only (the full study:
# scripts/robot-classes.py, docs/robot-classes.md)
if(TARGET _gymsim)
  add_test(NAME RobotClasses.ChainsMeetTheirTargets
           COMMAND ${GYMSIM_PYTHON_EXE} ${PROJECT_SOURCE_DIR}/scripts/robot-classes.py --build
                   ${CMAKE_BINARY_DIR} --robots 4 --seed 5 --class chain --class chain-wide --check)
  add_test(NAME RobotClasses.GymnastsNearTheirOrbitConverge
           COMMAND ${GYMSIM_PYTHON_EXE} ${PROJECT_SOURCE_DIR}/scripts/robot-classes.py --build
                   ${CMAKE_BINARY_DIR} --robots 2 --seed 5 --class gymnast-near --check)
  set_tests_properties(RobotClasses.ChainsMeetTheirTargets RobotClasses.GymnastsNearTheirOrbitConverge
                       PROPERTIES TIMEOUT 900 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# Nothing any test writes lands in the source tree: the tree's files before every other test,
# compared with them after all of them (tests/tree_check.py)
add_test(NAME Tree.Snapshot COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tree_check.py
                                    snapshot ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tree-before.txt)
add_test(NAME Tree.NothingLeftInTheSourceTree
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tree_check.py check
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tree-before.txt)
set_tests_properties(Tree.Snapshot PROPERTIES FIXTURES_SETUP source_tree)
set_tests_properties(Tree.NothingLeftInTheSourceTree PROPERTIES FIXTURES_CLEANUP source_tree)
get_property(all_tests DIRECTORY PROPERTY TESTS)
list(REMOVE_ITEM all_tests Tree.Snapshot Tree.NothingLeftInTheSourceTree)
set_tests_properties(${all_tests} PROPERTIES FIXTURES_REQUIRED source_tree)
