# The `gymsim` command line: parse, call the library, print.
add_executable(gymsim gymsim.cc cmd_run.cc cmd_shoot.cc cmd_genmodel.cc cmd_linearize.cc cmd_lyapunov.cc cmd_sweep.cc)
target_link_libraries(gymsim PRIVATE gymsim_plugins CLI11::CLI11 gymsim_warnings)
