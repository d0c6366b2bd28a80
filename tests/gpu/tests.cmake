# Rendering tests on the Vulkan device (lavapipe in CI), always with the validation layer.
file(GLOB FROND_GPU_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
add_executable(frond_gpu_tests ${FROND_GPU_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/image_diff.cpp)
target_link_libraries(frond_gpu_tests PRIVATE frond_player frond::gtest_main frond_warnings)
target_compile_definitions(frond_gpu_tests PRIVATE
    FROND_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
    FROND_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output"
    FROND_EXTERNAL_MODELS_DIR="${PROJECT_SOURCE_DIR}/tests/data/external")
gtest_discover_tests(frond_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT FROND_VALIDATION=1
                     DISCOVERY_TIMEOUT 60)
