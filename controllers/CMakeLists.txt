# Control mathematics on Eigen only: no MuJoCo header may be included here.
# Pole placement goes through SLICOT SB01BD (Fortran; Debian libslicot-dev), which needs
# LAPACK and BLAS at link time.
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_package(LAPACK REQUIRED)

add_library(gymsim_controllers STATIC
  composite_law.cc
  ddfc.cc
  ddfc_law.cc
  lqr.cc
  pole_placement.cc
)
target_include_directories(gymsim_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gymsim_controllers
  PUBLIC Eigen3::Eigen
  PRIVATE ${SLICOT_LIBRARY} LAPACK::LAPACK gymsim_warnings)
