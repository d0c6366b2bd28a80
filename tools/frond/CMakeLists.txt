find_package(CLI11 REQUIRED)
file(GLOB FROND_TOOL_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(frond ${FROND_TOOL_SOURCES})
target_link_libraries(frond PRIVATE frond_gpu frond_io CLI11::CLI11 frond_warnings)
# frond view: GLFW window, Dear ImGui panel (Debian's libimgui.a has the GLFW and Vulkan
# backends). SYSTEM keeps their headers out of frond's warnings.
find_package(glfw3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(frond PRIVATE glfw PkgConfig::IMGUI)
find_path(IMGUI_BACKENDS_DIR imgui_impl_vulkan.h PATH_SUFFIXES imgui/backends REQUIRED)
target_include_directories(frond SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS} ${IMGUI_BACKENDS_DIR})
# The commit a build came from, for `frond --version` and the bench report.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FROND_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FROND_COMMIT)
  set(FROND_COMMIT "unknown")
endif()
target_compile_definitions(frond PRIVATE FROND_VERSION="${PROJECT_VERSION}" FROND_COMMIT="${FROND_COMMIT}")
