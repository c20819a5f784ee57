# A program of your own with gymsim's controller in its mj_step loop, built against an installed
# gymsim:
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-embed && build-embed/embed_example
cmake_minimum_required(VERSION 3.25)
project(gymsim_embed_example LANGUAGES CXX)

find_package(gymsim CONFIG REQUIRED)

add_executable(embed_example main.cc)
target_compile_features(embed_example PRIVATE cxx_std_17)
target_link_libraries(embed_example PRIVATE gymsim::gymsim)
# the installed scenarios, for the default one
target_compile_definitions(embed_example PRIVATE GYMSIM_MODELS="${gymsim_MODELS_DIR}")
