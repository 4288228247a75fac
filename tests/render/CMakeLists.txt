# Rendering tests: scenes on Mosaic and on lavapipe through the loader, compared.
file(GLOB RENDER_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag)
mosaic_glsl_shaders(TARGET mosaic_render_test_shaders OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/shaders SOURCES ${RENDER_SHADERS})
mosaic_add_test(NAME render_test SOURCES render_test.cpp LIBS mosaic_vkutil mosaic_compute_runner mosaic_imagediff)
add_dependencies(render_test mosaic_render_test_shaders mosaic_icd)
target_compile_definitions(render_test PRIVATE MOSAIC_RENDER_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
