# Benchmarks and tools: image diff, the compute runner and its benchmark.
add_subdirectory(imagediff)
add_subdirectory(capture_layer)

add_library(mosaic_vkutil STATIC vkutil/driver.cpp render/scene_runner.cpp render/vk_objects.cpp
            render/shadow_map.cpp)
target_include_directories(mosaic_vkutil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_vkutil PUBLIC Vulkan::Vulkan)
target_compile_definitions(mosaic_vkutil PRIVATE MOSAIC_DEFAULT_MANIFEST="${PROJECT_BINARY_DIR}/mosaic_icd.x86_64.json")

# The scene set of the rendering tests and the benchmark, with its shaders.
file(GLOB SCENE_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/shaders/*.vert
     ${CMAKE_CURRENT_SOURCE_DIR}/render/shaders/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/render/shaders/*.geom)
mosaic_glsl_shaders(TARGET mosaic_scene_shaders OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/render/shaders
                    SOURCES ${SCENE_SHADERS})
add_library(mosaic_scenes STATIC render/scenes.cpp)
target_link_libraries(mosaic_scenes PUBLIC mosaic_vkutil mosaic_compute_runner)
target_compile_definitions(mosaic_scenes PRIVATE MOSAIC_SCENE_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/render/shaders")
add_dependencies(mosaic_scenes mosaic_scene_shaders)

add_library(mosaic_compute_runner STATIC compute/compute_runner.cpp compute/kernels.cpp)
target_include_directories(mosaic_compute_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_compute_runner PUBLIC mosaic_vkutil)

# mosaic-compute-bench: compute kernels on Mosaic and lavapipe, side by side.
file(GLOB BENCH_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compute/shaders/*.comp)
mosaic_glsl_shaders(TARGET mosaic_bench_shaders OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/compute/shaders SOURCES ${BENCH_SHADERS})
add_executable(mosaic-compute-bench compute/bench_main.cpp)
target_link_libraries(mosaic-compute-bench PRIVATE mosaic_compute_runner)
target_compile_definitions(mosaic-compute-bench PRIVATE
  MOSAIC_BENCH_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/compute/shaders")
add_dependencies(mosaic-compute-bench mosaic_bench_shaders mosaic_icd)


# mosaic-bench: the benchmark scene set, each driver in its own process, with
# errors, thread scaling, CSV/JSON and PNG charts.
add_executable(mosaic-bench bench/bench_main.cpp bench/bench_child.cpp bench/bench_scenes.cpp bench/chart.cpp)
target_link_libraries(mosaic-bench PRIVATE mosaic_scenes mosaic_imagediff)
target_compile_definitions(mosaic-bench PRIVATE MOSAIC_BENCH_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/compute/shaders")
add_dependencies(mosaic-bench mosaic_icd mosaic_bench_shaders)

# mosaic-layout-bench-linear / -tiled: the texel layout measurement
# (tools/layout_bench/layout_bench.cpp, raster/README.md "Texel layout"); the
# tiled build compiles the sampler again with the tiled address function.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(mosaic-layout-bench-linear layout_bench/layout_bench.cpp)
  target_link_libraries(mosaic-layout-bench-linear PRIVATE mosaic_raster benchmark::benchmark)
  add_executable(mosaic-layout-bench-tiled layout_bench/layout_bench.cpp ${PROJECT_SOURCE_DIR}/raster/sampler.cpp)
  target_link_libraries(mosaic-layout-bench-tiled PRIVATE mosaic_raster benchmark::benchmark)
  target_compile_definitions(mosaic-layout-bench-tiled PRIVATE MOSAIC_LAYOUT_TILED
    "MOSAIC_SAMPLER_TEXEL_ADDRESS=::mosaic::layout_bench::tiled_texel_address")
  target_compile_options(mosaic-layout-bench-tiled PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/layout_bench/tiled_address.h)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/raster/sampler.cpp TARGET_DIRECTORY mosaic-layout-bench-tiled
                              PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
endif()
