# Everything that touches mjModel/mjData: loading, scenarios, the event-exact
# loop, Poincaré maps, shooting, controller bindings, output files.
add_library(gymsim_plugins
  atomic_file.cc
  chain.cc
  composite_controller.cc
  composite_coordinates.cc
  control_binding.cc
  controller.cc
  ddfc_controller.cc
  json_output.cc
  linearize.cc
  lyapunov.cc
  model_builder.cc
  mpi_sweep.cc
  offscreen_renderer.cc
  mujoco_handles.cc
  parameters.cc
  periodic_orbit.cc
  png_file.cc
  poincare_map.cc
  recorder.cc
  run.cc
  run_files.cc
  scenario.cc
  simulator.cc
  sweep.cc
  text.cc
  video_encoder.cc
  video_reader.cc
)
target_include_directories(gymsim_plugins PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gymsim_plugins
  PUBLIC gymsim_controllers mujoco::mujoco Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE gymsim_warnings)
# The recorder: OSMesa off-screen rendering, FFmpeg's libraries, libpng.
find_package(PNG REQUIRED)
target_link_libraries(gymsim_plugins PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG)
# MPI for sweeps beyond one machine (plugins/mpi_sweep.h), when found
if(MPI_C_FOUND)
  target_compile_definitions(gymsim_plugins PRIVATE GYMSIM_WITH_MPI)
  target_link_libraries(gymsim_plugins PRIVATE MPI::MPI_C)
endif()
