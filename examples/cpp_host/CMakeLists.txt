# A host program that links frond's installed motion library (docs/embedding.md):
#   cmake -S examples/cpp_host -B /tmp/cpp_host -DCMAKE_PREFIX_PATH=<frond's install prefix>
cmake_minimum_required(VERSION 3.25)
project(frond_cpp_host LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(frond 0.1 CONFIG REQUIRED)
add_executable(cpp_host main.cpp)
target_link_libraries(cpp_host PRIVATE frond::motion)
