# Benchmarks and tools: image diff, the compute runner and its benchmark.
add_subdirectory(imagediff)

add_library(mosaic_compute_runner STATIC compute/compute_runner.cpp)
target_include_directories(mosaic_compute_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_compute_runner PUBLIC Vulkan::Vulkan)
