include(GoogleTest)  # GTest itself is found in third_party/

# Unit tests: the engine without Vulkan. Also run under AddressSanitizer + UBSan (preset asan).
file(GLOB FROND_UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(frond_unit_tests ${FROND_UNIT_TEST_SOURCES})
target_link_libraries(frond_unit_tests PRIVATE frond_app frond::gtest_main frond_warnings)
# The real plant models the model tests load, copied from ../shared/testdata/external with
# their SOURCE.txt licences (tests fail, not skip, when they are missing).
target_compile_definitions(frond_unit_tests PRIVATE
    FROND_EXTERNAL_MODELS_DIR="${PROJECT_SOURCE_DIR}/tests/data/external"
    FROND_PLANTS_DIR="${PROJECT_SOURCE_DIR}/plants"
    FROND_CLI_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/cli/data")
gtest_discover_tests(frond_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
include(${CMAKE_CURRENT_SOURCE_DIR}/api/tests.cmake)

if(FROND_BUILD_TOOLS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/gpu/tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/view/tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/install/tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/python/tests.cmake OPTIONAL)
endif()

# libFuzzer targets for the glTF and scene readers: preset fuzz (clang), run by tools/fuzz.
if(FROND_FUZZ)
  add_subdirectory(fuzz)
endif()

# The layers of docs/architecture.md (tools/check-layers), and that the check catches what it
# is for.
add_test(NAME check.layers_hold_and_violations_are_caught
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check/check_layers_catches.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check.layers_hold_and_violations_are_caught PROPERTIES LABELS check)
