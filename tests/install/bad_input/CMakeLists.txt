# A consumer of the installed package that feeds frond.h bad input (tests/install/install_ok.sh
# builds it under AddressSanitizer) and prints the package's version for the test to compare.
cmake_minimum_required(VERSION 3.25)
project(frond_bad_input LANGUAGES C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
find_package(frond CONFIG REQUIRED)
message(STATUS "frond_VERSION=${frond_VERSION}")
add_executable(bad_input bad_input.c)
target_link_libraries(bad_input PRIVATE frond::motion)
