# plugins/: everything that touches mjModel/mjData, one folder per concern, one static
# library per folder. The folders stand in one include order, lowest first:
#
#   base       text parsing, named parameters, Eigen -> JSON, files written whole, errors, exit
#              status (no MuJoCo)
#   mujoco     model and data handles, the mjcb_control trampoline, chain inspection, genmodel
#   sim        section and simulator, Poincare map, control-law interfaces, the closed loop
#   analysis   periodic orbits by shooting, Poincare-map Jacobians, Lyapunov spectra
#   control    the controllers, a folder each (control/<name>/) with its module,
#              and their registry
#   scenario   the parameter table, scenario files, a scenario's controller and run, summaries
#   embed      a scenario's controller in a program's own mj_step loop: the shared library
#              libgymsim (target gymsim_library, gymsim::gymsim; embed/include/gymsim/embed.h)
#   batch      sweeps over parameters, on threads and MPI ranks
#   render     off-screen pictures: renderer, encoder, video recorder, stick diagrams and videos
#
# A file may include headers of its own folder, of folders earlier in this list and of
# controllers/ (Eigen-only control mathematics); never of a later folder, of tools/ or of
# tests/. tests/layout_test.py checks this on every #include line (the list below is its input).
set(GYMSIM_PLUGIN_FOLDERS base mujoco sim analysis control scenario embed batch render
    PARENT_SCOPE)

# gymsim_<folder> links the folder before it (and so all below it), the libraries of what it may
# include.
function(gymsim_plugin folder below)
  add_library(gymsim_${folder} STATIC ${ARGN})
  target_include_directories(gymsim_${folder} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(gymsim_${folder} PUBLIC ${below} PRIVATE gymsim_warnings)
endfunction()

gymsim_plugin(base "Eigen3::Eigen;nlohmann_json::nlohmann_json;fmt::fmt;Threads::Threads"
  base/atomic_file.cc
  base/command_doc.cc
  base/field_error.cc
  base/json_output.cc
  base/parameters.cc
  base/signal_exit.cc
  base/text.cc
)
gymsim_plugin(mujoco "gymsim_base;mujoco::mujoco"
  mujoco/actuation.cc
  mujoco/body_inertia.cc
  mujoco/chain.cc
  mujoco/control_binding.cc
  mujoco/mjcf_includes.cc
  mujoco/model_builder.cc
  mujoco/mujoco_handles.cc
  mujoco/urdf.cc
)
# tinyxml2 (MuJoCo's own XML parser) expands includes before MuJoCo sees a model
# (mujoco/mjcf_includes.h)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
target_link_libraries(gymsim_mujoco PRIVATE PkgConfig::TINYXML2)
gymsim_plugin(sim gymsim_mujoco
  sim/closed_loop.cc
  sim/constraint_ledger.cc
  sim/poincare_map.cc
  sim/run_files.cc
  sim/run_record.cc
  sim/simulator.cc
)
gymsim_plugin(analysis gymsim_sim
  analysis/linearize.cc
  analysis/lyapunov.cc
  analysis/periodic_orbit.cc
  analysis/transverse.cc
)
# one folder per controller, each registered by one line in control/registry.cc: its sources
# are whatever its folder holds
file(GLOB controller_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/control/*/*.cc)
gymsim_plugin(control "gymsim_analysis;gymsim_controllers"
  control/controller.cc
  control/registry.cc
  ${controller_sources}
)
gymsim_plugin(scenario gymsim_control
  scenario/model_parameters.cc
  scenario/parameter_table.cc
  scenario/scenario.cc
  scenario/scenario_run.cc
)
# The installed library: its interface is embed/include/gymsim/embed.h alone (MuJoCo's headers and
# the standard library's), so a program links it without Eigen, SLICOT or FFmpeg; the static
# libraries inside it keep their symbols to themselves (--exclude-libs).
add_library(gymsim_library SHARED embed/embedded_controller.cc)
add_library(gymsim::gymsim ALIAS gymsim_library)
target_include_directories(gymsim_library PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/embed/include>
                                         $<INSTALL_INTERFACE:include>)
target_link_libraries(gymsim_library PUBLIC mujoco::mujoco PRIVATE gymsim_scenario gymsim_warnings)
target_link_options(gymsim_library PRIVATE -Wl,--exclude-libs,ALL)
target_compile_definitions(gymsim_library PRIVATE GYMSIM_VERSION="${PROJECT_VERSION}")
set_target_properties(gymsim_library PROPERTIES
  OUTPUT_NAME gymsim EXPORT_NAME gymsim VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

gymsim_plugin(batch gymsim_scenario
  batch/mpi_sweep.cc
  batch/sweep.cc
)
# MPI for sweeps beyond one machine (batch/mpi_sweep.h), when found
if(MPI_C_FOUND)
  target_compile_definitions(gymsim_batch PRIVATE GYMSIM_WITH_MPI)
  target_link_libraries(gymsim_batch PRIVATE MPI::MPI_C)
endif()
# OSMesa off-screen rendering, FFmpeg's libraries, libpng
gymsim_plugin(render gymsim_batch
  render/encoder_thread.cc
  render/insets.cc
  render/motion_sampler.cc
  render/offscreen_renderer.cc
  render/overlay.cc
  render/png_file.cc
  render/recorder.cc
  render/scene_decor.cc
  render/stick_canvas.cc
  render/stick_diagram.cc
  render/stick_figure.cc
  render/video_encoder.cc
)
target_link_libraries(gymsim_render PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG gymsim_libyuv PNG::PNG)

# the whole library, for the command line and the tests
add_library(gymsim_plugins INTERFACE)
target_link_libraries(gymsim_plugins INTERFACE gymsim_batch gymsim_render)
