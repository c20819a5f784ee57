include(GoogleTest)

# Test-only support code (tests/support/): reading videos back, the Lagrangian references,
# fixtures. Nothing under plugins/ may use it.
add_library(gymsim_test_support STATIC support/png_reader.cc support/video_reader.cc)
target_link_libraries(gymsim_test_support PUBLIC gymsim_plugins PRIVATE PkgConfig::FFMPEG PNG::PNG gymsim_warnings)

# One executable per test file; each test knows where the models and gymsim are.
function(gymsim_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE gymsim_test_support GTest::gtest_main gymsim_warnings)
  target_compile_definitions(${name} PRIVATE GYMSIM_MODELS_DIR="${GYMSIM_MODELS_DIR}"
                                             GYMSIM_EXE="$<TARGET_FILE:gymsim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  gymsim_test(${name})
endforeach()

# sweeps across 2 MPI ranks against one process (needs OpenMPI's mpiexec)
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME Sweep.MpiTwoRanksMatchOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh $<TARGET_FILE:gymsim> ${MPIEXEC_EXECUTABLE}
                   ${GYMSIM_MODELS_DIR})
  set_tests_properties(Sweep.MpiTwoRanksMatchOneProcess PROPERTIES TIMEOUT 300)
endif()
