# Rendering tests: scenes (tools/render) on Mosaic and on lavapipe through the loader, compared.
mosaic_add_test(NAME render_test SOURCES render_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_test mosaic_icd)
mosaic_add_test(NAME render_skip_test SOURCES skip_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_skip_test mosaic_icd)
mosaic_add_test(NAME render_fixed_function_test SOURCES fixed_function_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_fixed_function_test mosaic_icd)
mosaic_add_test(NAME render_fragment_control_test SOURCES fragment_control_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_fragment_control_test mosaic_icd)
mosaic_add_test(NAME render_bc_texture_test SOURCES bc_texture_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_bc_texture_test mosaic_icd)
mosaic_add_test(NAME render_gather_test SOURCES gather_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_gather_test mosaic_icd)
mosaic_add_test(NAME render_simd_width_test SOURCES simd_width_test.cpp LIBS mosaic_scenes)
target_compile_definitions(render_simd_width_test PRIVATE
  MOSAIC_BENCH_SHADER_DIR="${PROJECT_BINARY_DIR}/tools/compute/shaders"
  MOSAIC_API_SHADER_DIR="${PROJECT_BINARY_DIR}/tests/api/shaders")
add_dependencies(render_simd_width_test mosaic_icd mosaic_bench_shaders mosaic_api_test_shaders)
