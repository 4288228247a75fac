# The rendering engine: formats, transfers, (later) binning, tiles, sampling.
# Knows neither Vulkan objects nor SPIR-V.
add_library(mosaic_raster STATIC
  format.cpp
  transfer.cpp
)
target_include_directories(mosaic_raster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mosaic_raster PUBLIC mosaic_compiler Threads::Threads)
