# Rendering tests: scenes (tools/render) on Mosaic and on lavapipe through the loader, compared.
mosaic_add_test(NAME render_test SOURCES render_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_test mosaic_icd)
mosaic_add_test(NAME render_skip_test SOURCES skip_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_skip_test mosaic_icd)
mosaic_add_test(NAME render_fixed_function_test SOURCES fixed_function_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_fixed_function_test mosaic_icd)
mosaic_add_test(NAME render_fragment_control_test SOURCES fragment_control_test.cpp LIBS mosaic_scenes mosaic_imagediff)
add_dependencies(render_fragment_control_test mosaic_icd)
