# A Vulkan host that draws frond's plant with its own pipeline from the mesh and matrices that
# frond::motion gives (docs/embedding.md), headless: one frame into out.ppm.
#   cmake -S examples/vulkan_host -B /tmp/vulkan_host -DCMAKE_PREFIX_PATH=<frond's install prefix>
cmake_minimum_required(VERSION 3.25)
project(frond_vulkan_host LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(frond 0.1 CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
foreach(shader skin.vert flat.frag)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${shader}.spv
      COMMAND ${GLSLANG_VALIDATOR} -V --quiet -o ${CMAKE_CURRENT_BINARY_DIR}/${shader}.spv ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader})
  list(APPEND SPIRV ${CMAKE_CURRENT_BINARY_DIR}/${shader}.spv)
endforeach()
add_custom_target(vulkan_host_shaders DEPENDS ${SPIRV})
add_executable(vulkan_host main.cpp)
add_dependencies(vulkan_host vulkan_host_shaders)
target_compile_definitions(vulkan_host PRIVATE SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(vulkan_host PRIVATE frond::motion Vulkan::Vulkan)
