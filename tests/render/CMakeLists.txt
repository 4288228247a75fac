# Rendering tests: scenes on Mosaic and on lavapipe through the loader, compared.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
file(GLOB RENDER_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag)
set(RENDER_SPV)
foreach(src ${RENDER_SHADERS})
  get_filename_component(name ${src} NAME)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/shaders/${name}.spv)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -o ${out} ${src}
    DEPENDS ${src} VERBATIM)
  list(APPEND RENDER_SPV ${out})
endforeach()
add_custom_target(mosaic_render_test_shaders DEPENDS ${RENDER_SPV})
mosaic_add_test(NAME render_test SOURCES render_test.cpp LIBS mosaic_vkutil mosaic_compute_runner mosaic_imagediff)
add_dependencies(render_test mosaic_render_test_shaders mosaic_icd)
target_compile_definitions(render_test PRIVATE MOSAIC_RENDER_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/shaders")
