# frond_core: the paper's model and everything that needs neither Vulkan nor files.
file(GLOB FROND_CORE_SOURCES CONFIGURE_DEPENDS
    plant/*.cpp sim/*.cpp skin/*.cpp view/*.cpp)
add_library(frond_core STATIC ${FROND_CORE_SOURCES})
target_include_directories(frond_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(frond_core PUBLIC glm::glm Threads::Threads PRIVATE frond_warnings)

# frond_io: scene files (JSON), images, and the stage (what a frame draws, built from a scene).
file(GLOB FROND_IO_SOURCES CONFIGURE_DEPENDS scene/*.cpp io/*.cpp stage/*.cpp)
add_library(frond_io STATIC ${FROND_IO_SOURCES})
target_link_libraries(frond_io PUBLIC frond_core frond_model nlohmann_json::nlohmann_json PRIVATE frond_warnings stb)

# frond_model: plant models from glTF files. tinygltf's implementation is compiled in
# (engine/model/tinygltf.cpp) so that sanitizers see it; only the package's header is used.
find_package(TinyGLTF REQUIRED)
file(GLOB FROND_MODEL_SOURCES CONFIGURE_DEPENDS model/*.cpp)
add_library(frond_model STATIC ${FROND_MODEL_SOURCES})
target_include_directories(frond_model SYSTEM PRIVATE
    $<TARGET_PROPERTY:TinyGLTF::TinyGLTF,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(frond_model PUBLIC frond_core
    PRIVATE nlohmann_json::nlohmann_json stb frond_warnings)

# frond_gpu: the only code that includes Vulkan.
if(FROND_BUILD_TOOLS)
  find_package(Vulkan REQUIRED)
  file(GLOB FROND_GPU_SOURCES CONFIGURE_DEPENDS gpu/*.cpp)
  add_library(frond_gpu STATIC ${FROND_GPU_SOURCES})
  target_link_libraries(frond_gpu PUBLIC frond_core Vulkan::Vulkan PRIVATE frond_warnings)
  target_include_directories(frond_gpu PUBLIC ${PROJECT_BINARY_DIR}/generated)
endif()
