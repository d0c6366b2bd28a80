file(GLOB FROND_TOOL_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(frond ${FROND_TOOL_SOURCES})
# frond view's window and panel: GLFW and Dear ImGui's GLFW backend (the Vulkan side is in
# engine/gpu).
target_link_libraries(frond PRIVATE frond_player frond::glfw frond::imgui frond_warnings)
# The commit a build came from, for `frond --version` and the bench report.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FROND_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FROND_COMMIT)
  set(FROND_COMMIT "unknown")
endif()
target_compile_definitions(frond PRIVATE FROND_VERSION="${PROJECT_VERSION}" FROND_COMMIT="${FROND_COMMIT}")
