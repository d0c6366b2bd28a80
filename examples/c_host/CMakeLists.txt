# The C host (docs/embedding.md): C99 against frond.h and the installed motion library.
#   cmake -S examples/c_host -B /tmp/c_host -DCMAKE_PREFIX_PATH=<frond's install prefix>
cmake_minimum_required(VERSION 3.25)
project(frond_c_host LANGUAGES C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
find_package(frond 0.1 CONFIG REQUIRED)
add_executable(c_host main.c)
target_link_libraries(c_host PRIVATE frond::motion)
