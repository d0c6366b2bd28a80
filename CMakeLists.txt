cmake_minimum_required(VERSION 3.25)
project(frond VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FROND_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FROND_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang; preset fuzz)" OFF)
option(FROND_BUILD_TESTS "Build the test suite" ON)
option(FROND_BUILD_TOOLS "Build the frond program (needs Vulkan)" ON)
option(FROND_WERROR "Compiler warnings are errors (tools/test turns this on; tools/run does not)" OFF)

# Warnings as an INTERFACE target, linked by everything frond builds.
add_library(frond_warnings INTERFACE)
target_compile_options(frond_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wno-missing-field-initializers $<$<BOOL:${FROND_WERROR}>:-Werror>)

# Under the sanitizers and the fuzzer, line tables only (GCC's -g1, clang's -gline-tables-only,
# after the preset's -g): their stack traces keep file and line, and a file alone compiles in
# about two thirds of the time (hostile_input_test.cpp under ASan: 36 against 50 s). The whole
# ASan build was not measurably shorter: 1,025 s with it for every file, 982 s with it for
# step.cpp alone, one fresh run each.
if(FROND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FROND_FUZZ)
  add_compile_options(-gline-tables-only)
endif()

# GLM: radians everywhere, depth 0..1 as Vulkan wants, quaternions from glm/gtc.
add_compile_definitions(GLM_FORCE_RADIANS GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)

include(GNUInstallDirs)
add_subdirectory(third_party)
if(FROND_BUILD_TOOLS)
  add_subdirectory(shaders)
endif()
add_subdirectory(engine)
if(FROND_BUILD_TOOLS)
  add_subdirectory(tools/frond)
endif()
# The Python module (python/): in the release build only, not under the sanitizers or the fuzzer.
if(FROND_BUILD_TOOLS AND NOT FROND_SANITIZE)
  add_subdirectory(python)
endif()

# The installed package (cmake --install build/release --prefix P; --component motion for it
# alone): the public headers, frond::motion (engine/CMakeLists.txt) and the config a host's
# find_package(frond CONFIG) reads; its frond_VERSION is project()'s, which `frond --version`
# prints too.
include(CMakePackageConfigHelpers)
set(FROND_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/frond)
install(DIRECTORY include/frond DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT motion
    PATTERN renderer.hpp EXCLUDE)
install(EXPORT frondTargets NAMESPACE frond:: DESTINATION ${FROND_CMAKE_DIR} COMPONENT motion)
# --component renderer: frond::renderer (engine/CMakeLists.txt) and its header, in an export
# set of its own so that a prefix with motion alone still configures.
if(FROND_BUILD_TOOLS)
  install(FILES include/frond/renderer.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frond COMPONENT renderer)
  install(EXPORT frondRendererTargets NAMESPACE frond:: DESTINATION ${FROND_CMAKE_DIR} COMPONENT renderer)
endif()
configure_package_config_file(cmake/frondConfig.cmake.in ${PROJECT_BINARY_DIR}/frondConfig.cmake
    INSTALL_DESTINATION ${FROND_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/frondConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/frondConfig.cmake ${PROJECT_BINARY_DIR}/frondConfigVersion.cmake
    DESTINATION ${FROND_CMAKE_DIR} COMPONENT motion)

if(FROND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
