# A host that draws frond's plant with frond's own renderer (frond::renderer, docs/embedding.md):
#   cmake -S examples/render_host -B /tmp/render_host -DCMAKE_PREFIX_PATH=<frond's install prefix>
cmake_minimum_required(VERSION 3.25)
project(frond_render_host LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(frond 0.1 CONFIG REQUIRED COMPONENTS renderer)
add_executable(render_host main.cpp)
target_link_libraries(render_host PRIVATE frond::renderer)
