# SPIR-V -> Mosaic IR -> passes -> backends. Knows SPIR-V, not Vulkan objects.
add_library(mosaic_compiler INTERFACE)
target_include_directories(mosaic_compiler INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
