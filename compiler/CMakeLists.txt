# SPIR-V -> Mosaic IR -> passes -> backends. Knows SPIR-V, not Vulkan objects.
find_package(SPIRV-Tools REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)

set(MOSAIC_GLSL_GRAMMAR /usr/include/spirv/unified1/extinst.glsl.std.450.grammar.json CACHE FILEPATH "GLSL.std.450 grammar")
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${GEN_DIR}/spirv_tables.inc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_spirv_tables.py
          ${MOSAIC_SPIRV_GRAMMAR} ${MOSAIC_GLSL_GRAMMAR} ${GEN_DIR}/spirv_tables.inc
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_spirv_tables.py ${MOSAIC_SPIRV_GRAMMAR} ${MOSAIC_GLSL_GRAMMAR}
  COMMENT "Generating SPIR-V tables from the grammar")

add_library(mosaic_compiler STATIC
  ${GEN_DIR}/spirv_tables.inc
  spirv_tables.cpp
  spirv_reader.cpp
  lower_types.cpp
  lower_memory.cpp
  lower_image.cpp
  lower_arith.cpp
  lower_dot.cpp
  lower_int64.cpp
  lower_small_int.cpp
  lower_float16.cpp
  lower_float64.cpp
  atomic64.cpp
  lower_glsl.cpp
  lower_subgroup.cpp
  lower_cfg.cpp
  lower_module.cpp
  passes.cpp
  write_masks.cpp
  nan_payloads.cpp
  lockstep_loops.cpp
  ir_dump.cpp
  ir_verify.cpp
  glsl_math.cpp
  interp.cpp
  interp_memory.cpp
  image_call.cpp
  interp_image.cpp
  subgroup.cpp
  geometry.cpp
  interp_subgroup.cpp
  compiler.cpp
  background.cpp)
target_include_directories(mosaic_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(mosaic_compiler PRIVATE ${GEN_DIR})
target_link_libraries(mosaic_compiler PRIVATE SPIRV-Tools-opt SPIRV-Tools-static)

# The LLVM JIT backend (compiler/jit/). Only its files see LLVM's headers; it
# links the shared libLLVM so links stay fast. Without LLVM 19 the
# interpreter is the only backend.
option(MOSAIC_JIT "Build the LLVM JIT shader backend (needs LLVM 19)" ON)
set(MOSAIC_HAVE_JIT OFF CACHE INTERNAL "the JIT backend is built")
if(MOSAIC_JIT)
  find_package(LLVM 19.1 CONFIG QUIET PATHS /usr/lib/llvm-19/lib/cmake/llvm NO_DEFAULT_PATH)
  if(LLVM_FOUND)
    set(MOSAIC_HAVE_JIT ON CACHE INTERNAL "the JIT backend is built")
  else()
    message(WARNING "LLVM 19 not found (apt-get install llvm-19-dev): building without the JIT backend")
  endif()
endif()
if(MOSAIC_HAVE_JIT)
  set(JIT_SOURCES jit/jit_engine.cpp jit/jit_codegen.cpp jit/jit_codegen_ops.cpp jit/jit_codegen_f64.cpp jit/jit_codegen_math.cpp jit/jit_codegen_memory.cpp jit/jit_codegen_sample.cpp jit/jit_codegen_coro.cpp
      jit/jit_runtime.cpp jit/jit_fused.cpp jit/jit_fused_vertex.cpp
      jit/jit_disk_cache.cpp)
  target_sources(mosaic_compiler PRIVATE ${JIT_SOURCES})
  set(LLVM_FLAGS)
  foreach(dir ${LLVM_INCLUDE_DIRS})
    list(APPEND LLVM_FLAGS -isystem ${dir})  # system headers: LLVM's warnings are not ours
  endforeach()
  separate_arguments(LLVM_DEFS NATIVE_COMMAND "${LLVM_DEFINITIONS}")
  set_source_files_properties(${JIT_SOURCES} PROPERTIES COMPILE_OPTIONS "${LLVM_FLAGS};${LLVM_DEFS}")
  target_compile_definitions(mosaic_compiler PRIVATE MOSAIC_HAVE_JIT=1)
  target_link_libraries(mosaic_compiler PRIVATE LLVM)
endif()
