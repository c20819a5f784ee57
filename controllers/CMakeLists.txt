# Control mathematics on Eigen only: no MuJoCo header may be included here.
# Pole placement goes through SLICOT SB01BD and the discrete Riccati equation through SB02OD
# (Fortran; Debian libslicot-dev), which need LAPACK and BLAS at link time.
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_package(LAPACK REQUIRED)

# every source of the folder: a controller's mathematics is its own files, listed nowhere else
file(GLOB controller_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gymsim_controllers STATIC ${controller_sources})
target_include_directories(gymsim_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gymsim_controllers
  PUBLIC Eigen3::Eigen
  PRIVATE ${SLICOT_LIBRARY} LAPACK::LAPACK gymsim_warnings)

# The build keeps MuJoCo out: Debian puts its headers beside every other system header, so the
# controllers are compiled with a folder of same-named headers searched first, each of which
# stops the compiler with an #error. (tests/: Layout.ControllersCannotIncludeMuJoCo)
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(poison ${CMAKE_CURRENT_BINARY_DIR}/no_mujoco)
foreach(dir ${mujoco_includes})
  file(GLOB headers ${dir}/mujoco/*.h)
  foreach(header ${headers})
    get_filename_component(name ${header} NAME)
    foreach(copy mujoco/${name} ${name})
      file(WRITE ${poison}/${copy}
           "#error \"controllers/ is Eigen only: MuJoCo's headers are for plugins/\"\n")
    endforeach()
  endforeach()
endforeach()
target_include_directories(gymsim_controllers BEFORE PRIVATE ${poison})

# what the test builds: a controllers/ source that includes MuJoCo (it must not compile)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/includes_mujoco.cc "#include <mujoco/mujoco.h>\n")
add_library(gymsim_controllers_mujoco_probe OBJECT EXCLUDE_FROM_ALL
            ${CMAKE_CURRENT_BINARY_DIR}/includes_mujoco.cc)
target_include_directories(gymsim_controllers_mujoco_probe BEFORE PRIVATE ${poison})
target_link_libraries(gymsim_controllers_mujoco_probe PRIVATE Eigen3::Eigen)
