# The public C++ API through frond::motion alone (no engine header), as a host links it; also
# under the sanitizers (preset asan).
add_executable(frond_api_tests ${CMAKE_CURRENT_LIST_DIR}/api_test.cpp)
target_link_libraries(frond_api_tests PRIVATE frond_motion frond::gtest_main frond_warnings)
target_compile_definitions(frond_api_tests PRIVATE FROND_PLANTS_DIR="${PROJECT_SOURCE_DIR}/plants"
    FROND_EXPECTED_VERSION="${PROJECT_VERSION}")
# With the frond program built, its trace --csv is what the API's trace is checked against.
if(TARGET frond)
  target_compile_definitions(frond_api_tests PRIVATE FROND_BIN="$<TARGET_FILE:frond>")
  add_dependencies(frond_api_tests frond)
endif()
gtest_discover_tests(frond_api_tests TEST_PREFIX api. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The public renderer (include/frond/renderer.hpp) through frond::renderer alone, on the Vulkan
# device with the validation layer.
if(FROND_BUILD_TOOLS)
  add_executable(frond_renderer_tests ${CMAKE_CURRENT_LIST_DIR}/renderer_test.cpp)
  target_link_libraries(frond_renderer_tests PRIVATE frond_renderer frond::gtest_main frond_warnings)
  gtest_discover_tests(frond_renderer_tests TEST_PREFIX api. PROPERTIES LABELS gpu ENVIRONMENT FROND_VALIDATION=1
                       DISCOVERY_TIMEOUT 60)
endif()
