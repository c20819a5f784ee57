# The Python module: build/python/gymsim/ is the package (python/gymsim/__init__.py) with the
# compiled extension _gymsim inside; PYTHONPATH=build/python python3 -c "import gymsim".
# Debian's python3 (/usr/bin/python3, with python3-numpy) is the one it is built for.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(GYMSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(GYMSIM_PYTHON_EXE ${Python_EXECUTABLE} PARENT_SCOPE)
# gymsim.Sim steps with the embedded controller (plugins/embed/include/gymsim/embed.h): its source is built
# into the module, which links the static libraries rather than libgymsim
pybind11_add_module(_gymsim module.cc docs.cc laws.cc support.cc
                    ${PROJECT_SOURCE_DIR}/plugins/embed/embedded_controller.cc)
target_include_directories(_gymsim PRIVATE ${PROJECT_SOURCE_DIR}/plugins/embed/include)
target_link_libraries(_gymsim PRIVATE gymsim_plugins gymsim_warnings)
target_compile_definitions(_gymsim PRIVATE GYMSIM_VERSION="${PROJECT_VERSION}"
                                           GYMSIM_MODELS_DIR="${GYMSIM_MODELS_DIR}")
set_target_properties(_gymsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gymsim)
foreach(file __init__.py _gymsim.pyi py.typed)
  configure_file(gymsim/${file} ${CMAKE_BINARY_DIR}/python/gymsim/${file} COPYONLY)
endforeach()
