# GLSL to SPIR-V at build time; each shader becomes a header holding a uint32_t array, so the
# frond program carries its shaders and needs no files beside it at run time.
# glslangValidator is found in third_party/CMakeLists.txt.
set(FROND_SHADERS skin.vert static.vert plant.frag sim.comp cull.comp scenery.vert scenery.frag sky.vert sky.frag
    ground.frag shadow.frag)
set(FROND_SHADER_HEADERS)
set(FROND_SHADER_SOURCES)
foreach(shader ${FROND_SHADERS})
  string(REPLACE "." "_" symbol ${shader})
  set(out ${PROJECT_BINARY_DIR}/generated/shaders/${shader}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet --vn ${symbol}
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader} ${CMAKE_CURRENT_SOURCE_DIR}/shared.h
            ${CMAKE_CURRENT_SOURCE_DIR}/sky.glsl ${CMAKE_CURRENT_SOURCE_DIR}/shadow.glsl
            ${CMAKE_CURRENT_SOURCE_DIR}/wind_field.h
    COMMENT "glslangValidator ${shader}"
    VERBATIM)
  list(APPEND FROND_SHADER_HEADERS ${out})
  list(APPEND FROND_SHADER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${shader})
endforeach()
# The shadow pass's depth-only variants of the plants' vertex shaders (skin_depth.vert.h, ...).
foreach(shader skin static)
  set(out ${PROJECT_BINARY_DIR}/generated/shaders/${shader}_depth.vert.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet --vn ${shader}_depth_vert -DFROND_DEPTH_ONLY=1
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}.vert
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader}.vert ${CMAKE_CURRENT_SOURCE_DIR}/shared.h
    COMMENT "glslangValidator ${shader}.vert (depth only)"
    VERBATIM)
  list(APPEND FROND_SHADER_HEADERS ${out})
endforeach()

# shared.h's structs laid out by both languages must agree (tools/gpu-layout): a probe built
# from the header prints C++'s offsetof and sizeof of every member, glslang's reflection gives
# std430's, and the shaders' target fails, naming the struct and member, where they differ.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(FROND_GPU_LAYOUT ${PROJECT_SOURCE_DIR}/tools/gpu-layout)
set(probe_source ${PROJECT_BINARY_DIR}/generated/gpu_layout_probe.cpp)
add_custom_command(
  OUTPUT ${probe_source}
  COMMAND Python3::Interpreter ${FROND_GPU_LAYOUT} probe ${CMAKE_CURRENT_SOURCE_DIR}/shared.h ${probe_source}
  DEPENDS ${FROND_GPU_LAYOUT} ${CMAKE_CURRENT_SOURCE_DIR}/shared.h
  COMMENT "gpu-layout probe"
  VERBATIM)
add_executable(frond_gpu_layout_probe ${probe_source})
target_include_directories(frond_gpu_layout_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(frond_gpu_layout_probe PRIVATE frond::glm frond_warnings)
set(layout_stamp ${PROJECT_BINARY_DIR}/generated/shaders/gpu_layout.ok)
add_custom_command(
  OUTPUT ${layout_stamp}
  COMMAND Python3::Interpreter ${FROND_GPU_LAYOUT} compare --glslang ${GLSLANG_VALIDATOR}
          --probe $<TARGET_FILE:frond_gpu_layout_probe> --stamp ${layout_stamp} ${FROND_SHADER_SOURCES}
  DEPENDS frond_gpu_layout_probe ${FROND_GPU_LAYOUT} ${CMAKE_CURRENT_SOURCE_DIR}/shared.h ${FROND_SHADER_SOURCES}
  COMMENT "gpu-layout: shared.h's structs in C++ and std430"
  VERBATIM)
add_custom_target(frond_shaders DEPENDS ${FROND_SHADER_HEADERS} ${layout_stamp})
