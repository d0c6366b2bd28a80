file(GLOB FROND_TOOL_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(frond ${FROND_TOOL_SOURCES})
# frond view's window and panel: GLFW and Dear ImGui's GLFW backend (the Vulkan side is in
# engine/gpu).
target_link_libraries(frond PRIVATE frond_player frond::glfw frond::imgui frond_warnings)
# The commit a build came from, for `frond --version` and the bench report: written at every
# build, not at configure time, so that a build after a commit names that commit.
set(FROND_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/commit.cpp)
add_custom_target(frond_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${FROND_COMMIT_SOURCE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/commit.cmake
  BYPRODUCTS ${FROND_COMMIT_SOURCE}
  VERBATIM)
target_sources(frond PRIVATE ${FROND_COMMIT_SOURCE})
target_include_directories(frond PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(frond frond_commit)
target_compile_definitions(frond PRIVATE FROND_VERSION="${PROJECT_VERSION}")
