cmake_minimum_required(VERSION 3.25)
project(gymsim VERSION 0.1.0 DESCRIPTION "Simulation and control of underactuated link chains on MuJoCo"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# the static libraries also go into the Python module, a shared object
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GYMSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GYMSIM_MPI "Sweeps across processes with MPI (OpenMPI), when it is installed" ON)
option(GYMSIM_PYTHON "The Python module (pybind11), in build/python/gymsim" ON)

add_library(gymsim_warnings INTERFACE)
target_compile_options(gymsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

set(GYMSIM_MUJOCO_VERSION 2.2.2)
find_package(mujoco ${GYMSIM_MUJOCO_VERSION} REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
# libyuv (Chromium's colour conversion; Debian ships no pkg-config file for it): the video
# frames' RGB => yuv420p, ten times libswscale's speed for RGB24 at 1280x720
find_path(LIBYUV_INCLUDE_DIR libyuv.h REQUIRED)
find_library(LIBYUV_LIBRARY yuv REQUIRED)
add_library(gymsim_libyuv INTERFACE)
target_include_directories(gymsim_libyuv SYSTEM INTERFACE ${LIBYUV_INCLUDE_DIR})
target_link_libraries(gymsim_libyuv INTERFACE ${LIBYUV_LIBRARY})
if(GYMSIM_MPI)
  find_package(MPI COMPONENTS C)
endif()

# Where the shipped models live, for tests and the command line's defaults.
set(GYMSIM_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

add_subdirectory(controllers)
add_subdirectory(plugins)
add_subdirectory(tools)
if(GYMSIM_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install build --prefix P: bin/gymsim, lib/libgymsim.so, include/gymsim/,
# lib/cmake/gymsim/ (the package gymsim, target gymsim::gymsim), share/gymsim/ (models, the
# figure scripts the command line runs)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(GYMSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gymsim)
set(GYMSIM_INSTALL_MODELSDIR ${CMAKE_INSTALL_DATADIR}/gymsim/models)
install(TARGETS gymsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gymsim_library EXPORT gymsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY plugins/embed/include/gymsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${GYMSIM_INSTALL_MODELSDIR})
install(FILES tools/plot.py tools/plot_analysis.py tools/figure_support.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/gymsim/tools)
install(EXPORT gymsimTargets NAMESPACE gymsim:: DESTINATION ${GYMSIM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/gymsimConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/gymsimConfig.cmake
                              INSTALL_DESTINATION ${GYMSIM_INSTALL_CMAKEDIR}
                              PATH_VARS GYMSIM_INSTALL_MODELSDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gymsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gymsimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gymsimConfigVersion.cmake
        DESTINATION ${GYMSIM_INSTALL_CMAKEDIR})

if(GYMSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
