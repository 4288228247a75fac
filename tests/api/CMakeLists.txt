# API tests: through the real Vulkan loader (VK_ICD_FILENAMES = the build tree's
# manifest), with the Khronos validation layer on.
add_library(mosaic_vk_fixture STATIC vk_fixture.cpp)
target_include_directories(mosaic_vk_fixture PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(mosaic_vk_fixture PUBLIC Vulkan::Vulkan GTest::gtest)

mosaic_add_test(NAME api_instance_test SOURCES instance_test.cpp LIBS mosaic_vk_fixture)
mosaic_add_test(NAME api_sync_test SOURCES sync_test.cpp LIBS mosaic_vk_fixture)
mosaic_add_test(NAME api_alloc_failure_test SOURCES alloc_failure_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_instance_test mosaic_icd)

# vulkaninfo (Debian's vulkan-tools) on Mosaic must print no error. It is not
# built with the sanitizers, so it cannot load a sanitized ICD.
add_test(NAME vulkaninfo_clean
  COMMAND ${CMAKE_COMMAND} -DICD=${MOSAIC_ICD_JSON} -P ${CMAKE_CURRENT_SOURCE_DIR}/vulkaninfo_clean.cmake)
set_tests_properties(vulkaninfo_clean PROPERTIES LABELS no-sanitize)
mosaic_add_test(NAME api_transfer_test SOURCES transfer_test.cpp LIBS mosaic_vk_fixture)
mosaic_add_test(NAME api_transfer_image_test SOURCES transfer_image_test.cpp LIBS mosaic_vk_fixture)

# Compute shaders of the API tests, compiled at build time.
file(GLOB API_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
mosaic_glsl_shaders(TARGET mosaic_api_test_shaders OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/shaders SOURCES ${API_SHADERS})
mosaic_add_test(NAME api_compute_test SOURCES compute_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_compute_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_compute_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_diff_compute_test SOURCES diff_compute_test.cpp LIBS mosaic_compute_runner)
add_dependencies(api_diff_compute_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_diff_compute_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")

add_test(NAME install_manifest
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(install_manifest PROPERTIES LABELS no-sanitize)

# Queries, conditional rendering and indirect-count draws: graphics shaders too.
file(GLOB QUERY_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag)
mosaic_glsl_shaders(TARGET mosaic_api_graphics_shaders OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/shaders SOURCES ${QUERY_SHADERS})
foreach(t api_query_test api_indirect_draw_test api_conditional_rendering_test)
  string(REPLACE "api_" "" src ${t})
  mosaic_add_test(NAME ${t} SOURCES ${src}.cpp graphics_util.cpp LIBS mosaic_vk_fixture)
  add_dependencies(${t} mosaic_api_graphics_shaders mosaic_api_test_shaders mosaic_icd)
  target_compile_definitions(${t} PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
endforeach()
mosaic_add_test(NAME api_storage_image_test SOURCES storage_image_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_storage_image_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_storage_image_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_vulkan13_requirements_test SOURCES vulkan13_requirements_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_vulkan13_requirements_test mosaic_icd)
mosaic_add_test(NAME api_shader_features_test SOURCES shader_features_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_shader_features_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_shader_features_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_pipeline_cache_control_test SOURCES pipeline_cache_control_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_pipeline_cache_control_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_pipeline_cache_control_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_imageless_framebuffer_test SOURCES imageless_framebuffer_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_imageless_framebuffer_test mosaic_icd)
mosaic_add_test(NAME api_image_fetch_test SOURCES image_fetch_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_image_fetch_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_image_fetch_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_inline_uniform_block_test SOURCES inline_uniform_block_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(api_inline_uniform_block_test mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_inline_uniform_block_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
mosaic_add_test(NAME api_extension_commands_test SOURCES extension_commands_test.cpp LIBS mosaic_vk_fixture)
target_include_directories(api_extension_commands_test PRIVATE ${PROJECT_BINARY_DIR}/icd/generated)
add_dependencies(api_extension_commands_test mosaic_icd)
mosaic_add_test(NAME api_graphics_pipeline_library_test SOURCES graphics_pipeline_library_test.cpp graphics_util.cpp
                LIBS mosaic_vk_fixture)
add_dependencies(api_graphics_pipeline_library_test mosaic_api_graphics_shaders mosaic_api_test_shaders mosaic_icd)
target_compile_definitions(api_graphics_pipeline_library_test PRIVATE MOSAIC_API_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
