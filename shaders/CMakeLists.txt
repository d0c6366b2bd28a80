# GLSL to SPIR-V at build time; each shader becomes a header holding a uint32_t array, so the
# frond program carries its shaders and needs no files beside it at run time.
# glslangValidator is found in third_party/CMakeLists.txt.
set(FROND_SHADERS skin.vert static.vert plant.frag sim.comp cull.comp scenery.vert scenery.frag)
set(FROND_SHADER_HEADERS)
foreach(shader ${FROND_SHADERS})
  string(REPLACE "." "_" symbol ${shader})
  set(out ${PROJECT_BINARY_DIR}/generated/shaders/${shader}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet --vn ${symbol}
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader} ${CMAKE_CURRENT_SOURCE_DIR}/shared.h
    COMMENT "glslangValidator ${shader}"
    VERBATIM)
  list(APPEND FROND_SHADER_HEADERS ${out})
endforeach()
add_custom_target(frond_shaders DEPENDS ${FROND_SHADER_HEADERS})
