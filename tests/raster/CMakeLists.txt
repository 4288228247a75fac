# Tests of this layer; see tests/CMakeLists.txt for mosaic_add_test.
mosaic_add_test(NAME raster_format_tests
  SOURCES format_table_test.cpp half_test.cpp convert_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_transfer_tests
  SOURCES transfer_test.cpp blit_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_sampler_tests
  SOURCES sampler_test.cpp sampler_quad_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_bc_decode_tests
  SOURCES bc_decode_test.cpp bc_bptc_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_draw_tests
  SOURCES coverage_test.cpp interpolation_test.cpp fragment_ops_test.cpp pipeline_test.cpp skipping_test.cpp random_state_test.cpp query_counter_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_depth_tests
  SOURCES depth_test_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_line_tests
  SOURCES line_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_tessellator_tests
  SOURCES tessellator_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_assembly_tests
  SOURCES assembly_test.cpp
  LIBS mosaic_raster)
mosaic_add_test(NAME raster_small_triangle_tests
  SOURCES small_triangle_test.cpp
  LIBS mosaic_raster)
# Timings by hand (not a ctest): raster_bench [triangles] [width] [height] | raster_bench huge
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE mosaic_raster Threads::Threads)
target_include_directories(raster_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
mosaic_add_test(NAME raster_vertex_fused_tests
  SOURCES vertex_fused_state_test.cpp
  LIBS mosaic_raster)
