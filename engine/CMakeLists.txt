# One library per room of engine/, linked only downward (docs/architecture.md gives the order;
# tools/check-layers keeps the includes true to it). Each room's sources are its folder's .cpp.
function(frond_room name)
  cmake_parse_arguments(ROOM "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(frond_${name} STATIC ${ROOM_SOURCES})
  target_include_directories(frond_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(frond_${name} PUBLIC ${ROOM_PUBLIC} PRIVATE frond_warnings ${ROOM_PRIVATE})
endfunction()

# base: Result, files, the thread pool; headers only.
add_library(frond_base INTERFACE)
target_include_directories(frond_base INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(frond_base INTERFACE frond::threads)

file(GLOB PLANT CONFIGURE_DEPENDS plant/*.cpp)
frond_room(plant SOURCES ${PLANT} PUBLIC frond_base frond::glm PRIVATE frond::meshoptimizer)
file(GLOB SIM CONFIGURE_DEPENDS sim/*.cpp)
frond_room(sim SOURCES ${SIM} PUBLIC frond_plant PRIVATE frond::hwy)
# The step's kernels (sim/step.cpp over sim/step-inl.h) run one code for stepSim's one lane and
# the batch's many; fused multiply-adds, which GCC would form from Highway's separate Mul and Add
# where it chose to (per target, per loop), would round the two differently.
set_source_files_properties(sim/step.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Instrumented, step.cpp's kernels were the longest compile of tools/test by far: GCC with ASan
# and UBSan took 16 minutes for Highway's five x86 instruction sets, clang with the fuzzer's
# instrumentation 18 (42 s without it). The asan build keeps the kernels machines pick (AVX3,
# AVX2) and the scalar fallback; the fuzz build, whose readers never step a plant, compiles this
# file uninstrumented.
if(FROND_SANITIZE)
  set_property(SOURCE sim/step.cpp APPEND PROPERTY COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4)")
endif()
if(FROND_FUZZ)
  set_property(SOURCE sim/step.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=all)
endif()
file(GLOB SKIN CONFIGURE_DEPENDS skin/*.cpp)
frond_room(skin SOURCES ${SKIN} PUBLIC frond_plant)
file(GLOB MODEL CONFIGURE_DEPENDS model/*.cpp)
frond_room(model SOURCES ${MODEL} PUBLIC frond_plant PRIVATE frond::tinygltf frond::json frond::stb)
file(GLOB LSYS CONFIGURE_DEPENDS lsys/*.cpp)
frond_room(lsys SOURCES ${LSYS} PUBLIC frond_model frond_plant)
file(GLOB CAMERA CONFIGURE_DEPENDS camera/*.cpp)
frond_room(camera SOURCES ${CAMERA} PUBLIC frond::glm)
file(GLOB IMAGE CONFIGURE_DEPENDS image/*.cpp)
frond_room(image SOURCES ${IMAGE} PUBLIC frond_base PRIVATE frond::stb)
file(GLOB PLOT CONFIGURE_DEPENDS plot/*.cpp)
frond_room(plot SOURCES ${PLOT} PUBLIC frond_base)
file(GLOB SCENE CONFIGURE_DEPENDS scene/*.cpp)
frond_room(scene SOURCES ${SCENE} PUBLIC frond_sim frond_camera frond_image PRIVATE frond::json)
file(GLOB STAGE CONFIGURE_DEPENDS stage/*.cpp)
frond_room(stage SOURCES ${STAGE} PUBLIC frond_scene frond_sim frond_skin frond_model frond_lsys frond_camera)

# gpu: the only code that includes Vulkan (and the window surface and overlay that need it).
if(FROND_BUILD_TOOLS)
  file(GLOB GPU CONFIGURE_DEPENDS gpu/*.cpp)
  frond_room(gpu SOURCES ${GPU} PUBLIC frond_stage frond::vulkan PRIVATE frond::glfw frond::imgui)
  target_include_directories(frond_gpu PUBLIC ${PROJECT_BINARY_DIR}/generated)
  add_dependencies(frond_gpu frond_shaders)
endif()

# app: what every command shares. frond_app needs no Vulkan (flags to scene, bake sampling,
# trace files), so the unit tests link it under the sanitizers too; frond_player is the frame
# player over engine/gpu.
set(APP_PLAYER ${CMAKE_CURRENT_SOURCE_DIR}/app/player.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/cpu_skinning.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/app/trace_device.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/bake_device.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/app/bench.cpp)
file(GLOB APP CONFIGURE_DEPENDS app/*.cpp)
list(REMOVE_ITEM APP ${APP_PLAYER})
frond_room(app SOURCES ${APP} PUBLIC frond_stage frond_image frond_plot frond::cli11)
if(FROND_BUILD_TOOLS)
  frond_room(player SOURCES ${APP_PLAYER} PUBLIC frond_app frond_gpu)
endif()

# api: frond::motion, the library a host installs and links (include/frond/frond.hpp and its C
# twin frond.h; docs/embedding.md). One shared library over the rooms below, linked privately
# and folded in: only the API's symbols are exported (visibility hidden, the rooms' archives
# excluded), so a host needs none of frond's dependencies' headers or packages.
set_target_properties(frond_plant frond_sim frond_skin frond_model frond_lsys frond_camera frond_image
    frond_plot frond_scene frond_stage frond_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
file(GLOB API CONFIGURE_DEPENDS api/*.cpp)
list(REMOVE_ITEM API ${CMAKE_CURRENT_SOURCE_DIR}/api/renderer.cpp)  # frond_renderer's, below
add_library(frond_motion SHARED ${API})
add_library(frond::motion ALIAS frond_motion)
target_include_directories(frond_motion PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(frond_motion PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(frond_motion PRIVATE frond_app frond_stage frond_warnings)
target_compile_definitions(frond_motion PRIVATE FROND_VERSION="${PROJECT_VERSION}")
target_link_options(frond_motion PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(frond_motion PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME motion)
install(TARGETS frond_motion EXPORT frondTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT motion
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# api: frond::renderer, the offscreen renderer a host draws a frond::api::Field with
# (include/frond/renderer.hpp). A shared library over frond::motion (the Field, linked publicly)
# with engine/gpu folded in as frond_motion folds its rooms: hidden, archives excluded, and
# --as-needed so that the viewer's GLFW, which the offscreen path never calls, is not needed.
# Its shaders are compiled into engine/gpu (build/generated/shaders/*.h), so nothing is read
# from the build tree at run time.
if(FROND_BUILD_TOOLS)
  set_target_properties(frond_gpu PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(frond_renderer SHARED api/renderer.cpp)
  add_library(frond::renderer ALIAS frond_renderer)
  target_include_directories(frond_renderer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(frond_renderer PUBLIC frond_motion PRIVATE frond_gpu frond_warnings)
  target_link_options(frond_renderer PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
  set_target_properties(frond_renderer PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME renderer INSTALL_RPATH "$ORIGIN")
  install(TARGETS frond_renderer EXPORT frondRendererTargets
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT renderer
      INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
