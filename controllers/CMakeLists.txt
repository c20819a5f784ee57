# Control mathematics on Eigen only: no MuJoCo header may be included here.
add_library(gymsim_controllers INTERFACE)
target_include_directories(gymsim_controllers INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gymsim_controllers INTERFACE Eigen3::Eigen)
