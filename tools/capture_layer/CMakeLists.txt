# VK_LAYER_MOSAIC_capture: saves a presented frame as PNG and times frames, with
# any driver. Its manifest sits next to it: VK_LAYER_PATH=<build>/tools/capture_layer.
add_library(VkLayer_mosaic_capture SHARED capture_layer.cpp)
target_link_libraries(VkLayer_mosaic_capture PRIVATE mosaic_imagediff)
target_include_directories(VkLayer_mosaic_capture PRIVATE ${Vulkan_INCLUDE_DIRS})
set_target_properties(VkLayer_mosaic_capture PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/VkLayer_mosaic_capture.json CONTENT
"{
    \"file_format_version\": \"1.1.0\",
    \"layer\": {
        \"name\": \"VK_LAYER_MOSAIC_capture\",
        \"type\": \"GLOBAL\",
        \"library_path\": \"$<TARGET_FILE:VkLayer_mosaic_capture>\",
        \"api_version\": \"1.3.0\",
        \"implementation_version\": \"1\",
        \"description\": \"Mosaic: saves presented frame MOSAIC_CAPTURE_FRAME as PNG, times frames\"
    }
}
")
