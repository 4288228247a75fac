# Benchmarks and tools (mosaic-bench, image diff) live here.
