# mosaic_imagediff: PNG I/O and image comparison, used by the rendering tests
# (Mosaic vs lavapipe) and by mosaic-bench. mosaic-imagediff is its CLI.
find_package(PNG REQUIRED)

add_library(mosaic_imagediff STATIC png_io.cpp compare.cpp)
# Position independent: the capture layer (a shared library) links it too.
set_target_properties(mosaic_imagediff PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mosaic_imagediff PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mosaic_imagediff PUBLIC PNG::PNG)

add_executable(mosaic-imagediff main.cpp)
target_link_libraries(mosaic-imagediff PRIVATE mosaic_imagediff)
