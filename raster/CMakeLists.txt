# The rendering engine: formats, transfers, (later) binning, tiles, sampling.
# Knows neither Vulkan objects nor SPIR-V.
set(MOSAIC_RASTER_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${MOSAIC_RASTER_GEN}/format_table.inc ${MOSAIC_RASTER_GEN}/raster/format_ids.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MOSAIC_RASTER_GEN}/raster
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_formats.py ${MOSAIC_VK_XML} ${MOSAIC_RASTER_GEN}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_formats.py ${MOSAIC_VK_XML}
  COMMENT "Generating the format table from vk.xml"
  VERBATIM)

add_library(mosaic_raster STATIC
  format.cpp
  format_convert.cpp
  srgb.cpp
  transfer.cpp
  blit.cpp
  sampler.cpp
  sampler_quad.cpp
  sampler_inline.cpp
  bc_decode.cpp
  bc_decode_bptc.cpp
  storage_image.cpp
  compute.cpp
  thread_pool.cpp
  ${MOSAIC_RASTER_GEN}/format_table.inc
  ${MOSAIC_RASTER_GEN}/raster/format_ids.h
)
target_include_directories(mosaic_raster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${MOSAIC_RASTER_GEN})
target_link_libraries(mosaic_raster PUBLIC mosaic_compiler Threads::Threads)

# The tiled renderer (DESIGN §2 steps 3-5): front end, binning, back end.
target_sources(mosaic_raster PRIVATE
  arena.cpp
  vertex_fetch.cpp
  front_end.cpp
  geometry_stage.cpp
  tessellator.cpp
  tessellation_stage.cpp
  clip.cpp
  setup.cpp
  fragment_fused.cpp
  vertex_fused.cpp
  line_setup.cpp
  rasterize.cpp
  fragment.cpp
  blend.cpp
  tile.cpp
  renderer.cpp
)
# The per-pixel and per-texel loops are written as structure-of-arrays loops
# over the lanes of a SIMD group; -O3 vectorizes them (no fast-math, no FMA
# contraction beyond the baseline ISA, so results are unchanged). -fno-trapping-math
# lets selects around divisions vectorize; it changes no value, only which
# floating-point exception flags may be raised.
set_source_files_properties(rasterize.cpp fragment.cpp blend.cpp tile.cpp sampler.cpp sampler_quad.cpp bc_decode.cpp bc_decode_bptc.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
