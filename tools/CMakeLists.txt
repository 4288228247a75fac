# Benchmarks and tools (mosaic-bench, image diff) live here.
add_subdirectory(imagediff)
