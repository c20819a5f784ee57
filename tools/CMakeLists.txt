# The `gymsim` command line: parse, call the library, print. Its subcommands are a library of
# their own, which the Python module also reads (each function's help is the subcommand's).
add_library(gymsim_cli STATIC
  command_support.cc
  cmd_bench.cc
  cmd_convert.cc
  cmd_genmodel.cc
  cmd_linearize.cc
  cmd_parameters.cc
  cmd_lyapunov.cc
  cmd_plot.cc
  cmd_render.cc
  cmd_run.cc
  cmd_shoot.cc
  cmd_sweep.cc
)
target_link_libraries(gymsim_cli PUBLIC gymsim_plugins CLI11::CLI11 PRIVATE gymsim_warnings)
# the shipped files (models, figure scripts) are found beside an installed gymsim, else here
target_compile_definitions(gymsim_cli PRIVATE GYMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(gymsim gymsim.cc)
target_link_libraries(gymsim PRIVATE gymsim_cli gymsim_warnings)
target_compile_definitions(gymsim PRIVATE GYMSIM_VERSION="${PROJECT_VERSION}")

# gymsim plot runs tools/plot.py with a python3 that has matplotlib: Debian's
# /usr/bin/python3 (python3-matplotlib) first, else python3 on PATH; $GYMSIM_PYTHON overrides.
find_program(GYMSIM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(GYMSIM_PYTHON3 python3)
if(NOT GYMSIM_PYTHON3)
  set(GYMSIM_PYTHON3 python3)
endif()
target_compile_definitions(gymsim_cli PRIVATE GYMSIM_PYTHON="${GYMSIM_PYTHON3}")

# Render speed: the shipped recorder against a naive one-thread loop (not a test).
add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE gymsim_plugins CLI11::CLI11 gymsim_warnings)
target_compile_definitions(bench_render PRIVATE GYMSIM_MODELS_DIR="${GYMSIM_MODELS_DIR}")
