# Benchmarks and tools: image diff, the compute runner and its benchmark.
add_subdirectory(imagediff)

add_library(mosaic_vkutil STATIC vkutil/driver.cpp render/scene_runner.cpp)
target_include_directories(mosaic_vkutil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_vkutil PUBLIC Vulkan::Vulkan)
target_compile_definitions(mosaic_vkutil PRIVATE MOSAIC_DEFAULT_MANIFEST="${PROJECT_BINARY_DIR}/mosaic_icd.x86_64.json")

add_library(mosaic_compute_runner STATIC compute/compute_runner.cpp)
target_include_directories(mosaic_compute_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_compute_runner PUBLIC mosaic_vkutil)

# mosaic-compute-bench: compute kernels on Mosaic and lavapipe, side by side.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
file(GLOB BENCH_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compute/shaders/*.comp)
set(BENCH_SPV)
foreach(src ${BENCH_SHADERS})
  get_filename_component(name ${src} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/compute/shaders/${name}.spv)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/compute/shaders
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -o ${out} ${src}
    DEPENDS ${src} VERBATIM)
  list(APPEND BENCH_SPV ${out})
endforeach()
add_custom_target(mosaic_bench_shaders ALL DEPENDS ${BENCH_SPV})
add_executable(mosaic-compute-bench compute/bench_main.cpp)
target_link_libraries(mosaic-compute-bench PRIVATE mosaic_compute_runner)
target_compile_definitions(mosaic-compute-bench PRIVATE
  MOSAIC_BENCH_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/compute/shaders")
add_dependencies(mosaic-compute-bench mosaic_bench_shaders mosaic_icd)
