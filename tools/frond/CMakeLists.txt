find_package(CLI11 REQUIRED)
file(GLOB FROND_TOOL_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(frond ${FROND_TOOL_SOURCES})
target_link_libraries(frond PRIVATE frond_gpu frond_io CLI11::CLI11 frond_warnings)
# The commit a build came from, for `frond --version` and the bench report.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FROND_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FROND_COMMIT)
  set(FROND_COMMIT "unknown")
endif()
target_compile_definitions(frond PRIVATE FROND_VERSION="${PROJECT_VERSION}" FROND_COMMIT="${FROND_COMMIT}")
