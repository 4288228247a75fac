# Tests of the compiler layer: GLSL compute shaders (glslangValidator) and
# SPIR-V assembly (spirv-as) compiled at build time, run in the interpreter.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_AS spirv-as REQUIRED)

set(SHADER_OUT ${CMAKE_CURRENT_BINARY_DIR}/shaders)
file(GLOB GLSL_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp
     ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag
     ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.geom)
file(GLOB ASM_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.spvasm)
set(SPV_FILES)
foreach(src ${GLSL_SHADERS})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(ext ${src} LAST_EXT)
  string(SUBSTRING ${ext} 1 -1 stage)
  if(NOT stage STREQUAL "comp")
    set(name ${name}_${stage})  # basic.vert -> basic_vert.spv
  endif()
  set(out ${SHADER_OUT}/${name}.spv)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SHADER_OUT}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -S ${stage} -o ${out} ${src}
    DEPENDS ${src} COMMENT "glslang ${name}.comp" VERBATIM)
  list(APPEND SPV_FILES ${out})
endforeach()
foreach(src ${ASM_SHADERS})
  get_filename_component(name ${src} NAME_WE)
  set(out ${SHADER_OUT}/${name}.spv)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SHADER_OUT}
    COMMAND ${SPIRV_AS} --target-env vulkan1.3 -o ${out} ${src}
    DEPENDS ${src} COMMENT "spirv-as ${name}.spvasm" VERBATIM)
  list(APPEND SPV_FILES ${out})
endforeach()
add_custom_target(mosaic_compiler_test_shaders DEPENDS ${SPV_FILES})

set(COMPILER_TESTS
  compiler_math_test math_test.cpp
  compiler_arith_test arith_test.cpp
  compiler_vector_test vector_test.cpp
  compiler_control_test control_test.cpp
  compiler_memory_test memory_test.cpp
  compiler_glsl_test glsl_test.cpp
  compiler_workgroup_test workgroup_test.cpp
  compiler_asm_test asm_test.cpp
  compiler_robust_test robust_test.cpp
  compiler_reflect_test reflect_test.cpp
  compiler_graphics_test graphics_test.cpp
  compiler_composite_test composite_test.cpp
  compiler_dot_test dot_test.cpp
  compiler_subgroup_test subgroup_test.cpp
  compiler_subgroup_types_test subgroup_types_test.cpp
  compiler_int64_test int64_test.cpp
  compiler_small_int_test small_int_test.cpp
  compiler_storage_small_test storage_small_test.cpp
  compiler_float16_test float16_test.cpp
  compiler_physical_test physical_test.cpp
  compiler_geometry_test geometry_test.cpp
  compiler_float64_test float64_test.cpp
  compiler_atomic64_test atomic64_test.cpp
  compiler_prepare_test prepare_test.cpp)
# The harness is built once and shared by every test program.
add_library(mosaic_compiler_harness STATIC harness.cpp)
target_link_libraries(mosaic_compiler_harness PUBLIC mosaic_compiler GTest::gtest)
target_include_directories(mosaic_compiler_harness PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(mosaic_compiler_harness PUBLIC MOSAIC_TEST_SHADER_DIR="${SHADER_OUT}")
while(COMPILER_TESTS)
  list(POP_FRONT COMPILER_TESTS tname tsrc)
  mosaic_add_test(NAME ${tname} SOURCES ${tsrc} LIBS mosaic_compiler_harness mosaic_compiler LABELS compiler)
  add_dependencies(${tname} mosaic_compiler_test_shaders)
  target_compile_definitions(${tname} PRIVATE MOSAIC_TEST_SHADER_DIR="${SHADER_OUT}")
endwhile()
# Image instructions with raster's real sampler behind the callbacks.
mosaic_add_test(NAME compiler_texture_test SOURCES texture_test.cpp
  LIBS mosaic_compiler_harness mosaic_compiler mosaic_raster LABELS compiler)
add_dependencies(compiler_texture_test mosaic_compiler_test_shaders)
mosaic_add_test(NAME compiler_inline_sample_test SOURCES inline_sample_test.cpp
  LIBS mosaic_compiler_harness mosaic_compiler mosaic_raster LABELS compiler)
add_dependencies(compiler_inline_sample_test mosaic_compiler_test_shaders)
mosaic_add_test(NAME compiler_gather_test SOURCES gather_test.cpp
  LIBS mosaic_compiler_harness mosaic_compiler mosaic_raster LABELS compiler)
add_dependencies(compiler_gather_test mosaic_compiler_test_shaders)
mosaic_add_test(NAME compiler_storage_test SOURCES storage_test.cpp
  LIBS mosaic_compiler_harness mosaic_compiler mosaic_raster LABELS compiler)
add_dependencies(compiler_storage_test mosaic_compiler_test_shaders)
# Which register writes may ignore the execution mask, on hand-written programs.
mosaic_add_test(NAME compiler_write_masks_test SOURCES write_masks_test.cpp LIBS mosaic_compiler LABELS compiler)
# Which registers' NaN payloads no result sees, on hand-written programs.
mosaic_add_test(NAME compiler_nan_payloads_test SOURCES nan_payloads_test.cpp LIBS mosaic_compiler LABELS compiler)
# The JIT against the interpreter on random programs.
if(MOSAIC_HAVE_JIT)
  mosaic_add_test(NAME compiler_jit_diff_test SOURCES jit_diff_test.cpp random_program.cpp
    LIBS mosaic_compiler LABELS compiler)
  mosaic_add_test(NAME compiler_jit_math_test SOURCES jit_math_test.cpp LIBS mosaic_compiler LABELS compiler)
  # Workgroup barriers on the JIT's coroutines (and the interpreter) against values computed in C++.
  mosaic_add_test(NAME compiler_barrier_test SOURCES barrier_test.cpp
    LIBS mosaic_compiler_harness mosaic_compiler LABELS compiler)
  add_dependencies(compiler_barrier_test mosaic_compiler_test_shaders)
  # The on-disk cache of machine code: links from disk, damaged entries, the switches, eviction.
  mosaic_add_test(NAME compiler_disk_cache_test SOURCES disk_cache_test.cpp
    LIBS mosaic_compiler_harness mosaic_compiler LABELS compiler)
  add_dependencies(compiler_disk_cache_test mosaic_compiler_test_shaders)
endif()
