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
  lower_glsl.cpp
  lower_cfg.cpp
  lower_module.cpp
  passes.cpp
  ir_dump.cpp
  ir_verify.cpp
  glsl_math.cpp
  interp.cpp
  interp_memory.cpp
  image_call.cpp
  interp_image.cpp
  compiler.cpp)
target_include_directories(mosaic_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(mosaic_compiler PRIVATE ${GEN_DIR})
target_link_libraries(mosaic_compiler PRIVATE SPIRV-Tools-opt SPIRV-Tools-static)
