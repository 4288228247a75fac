# The Vulkan API layer: loader interface, objects, command recording, queues.
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(STRINGS ${Vulkan_INCLUDE_DIR}/vulkan/vulkan_core.h MOSAIC_VK_HEADER_LINE REGEX "^#define VK_HEADER_VERSION ")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" MOSAIC_VK_HEADER_VERSION "${MOSAIC_VK_HEADER_LINE}")
add_custom_command(
  OUTPUT ${GEN_DIR}/entrypoints.h ${GEN_DIR}/entrypoints.cpp ${GEN_DIR}/vk_names.h ${GEN_DIR}/vk_names.cpp
         ${GEN_DIR}/extension_commands.h
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_entrypoints.py ${MOSAIC_VK_XML} ${GEN_DIR}
  DEPENDS gen/gen_entrypoints.py gen/extensions.py ${MOSAIC_VK_XML}
  COMMENT "Generating entry points from vk.xml")
add_custom_command(
  OUTPUT ${GEN_DIR}/features_gen.cpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_feature_structs.py ${MOSAIC_VK_XML} ${GEN_DIR}/features_gen.cpp
  DEPENDS gen/gen_feature_structs.py ${MOSAIC_VK_XML}
  COMMENT "Generating feature/property structure copies from vk.xml")

add_library(mosaic_icd SHARED
  ${GEN_DIR}/entrypoints.cpp
  ${GEN_DIR}/vk_names.cpp
  ${GEN_DIR}/features_gen.cpp
  alloc.cpp
  arena.cpp
  bound_resources.cpp
  buffer.cpp
  cmd_bind.cpp
  cmd_push_descriptor.cpp
  cmd_compute.cpp
  cmd_conditional.cpp
  cmd_draw.cpp
  cmd_image.cpp
  cmd_query.cpp
  cmd_render_pass.cpp
  cmd_sync.cpp
  cmd_transfer.cpp
  command_buffer.cpp
  debug.cpp
  descriptor_set.cpp
  device.cpp
  device_address.cpp
  device_group.cpp
  dynamic_state.cpp
  format_properties.cpp
  graphics_pipeline.cpp
  graphics_state.cpp
  image.cpp
  instance.cpp
  loader_interface.cpp
  memory.cpp
  physical_device.cpp
  pipeline.cpp
  pipeline_cache.cpp
  query_pool.cpp
  queue.cpp
  render_pass.cpp
  sampler.cpp
  sync.cpp
  watchdog.cpp
  wsi_surface.cpp
  wsi_swapchain.cpp
  wsi_wayland.cpp
  wsi_x11.cpp
)
target_include_directories(mosaic_icd PUBLIC ${PROJECT_SOURCE_DIR} ${GEN_DIR})
# X and Wayland client libraries are opened with dlopen (wsi_x11.cpp,
# wsi_wayland.cpp): headers only, no link.
target_link_libraries(mosaic_icd PRIVATE mosaic_raster mosaic_compiler Threads::Threads ${CMAKE_DL_LIBS})
# Only the loader interface is exported; everything else is reached through it.
set_target_properties(mosaic_icd PROPERTIES
  OUTPUT_NAME mosaic_icd
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# -z nodelete: the loader dlcloses the ICD at vkDestroyInstance, but the JIT's
# LLVM state (one ORC engine per process, LLVM's own globals and atexit
# handlers) cannot be torn down and reloaded safely; staying resident is what
# Mesa's LLVM drivers do too, and it keeps that state reachable for LeakSanitizer.
target_link_options(mosaic_icd PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mosaic_icd.map -Wl,--no-undefined
                    -Wl,-z,nodelete)
set_property(TARGET mosaic_icd APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mosaic_icd.map)

# The build tree's manifest points at the built library, so that
# VK_ICD_FILENAMES=<build>/mosaic_icd.x86_64.json works without installing.
set(MOSAIC_LIBRARY_PATH $<TARGET_FILE:mosaic_icd>)
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/mosaic_icd.x86_64.json CONTENT
"{
    \"file_format_version\": \"1.0.0\",
    \"ICD\": {
        \"library_path\": \"$<TARGET_FILE:mosaic_icd>\",
        \"api_version\": \"1.3.${MOSAIC_VK_HEADER_VERSION}\"
    }
}
")
include(GNUInstallDirs)
install(TARGETS mosaic_icd LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The installed manifest names the installed library; it is written at install
# time so that `cmake --install build --prefix P` points at P.
install(CODE "
  set(prefix \"\${CMAKE_INSTALL_PREFIX}\")
  file(WRITE \"\$ENV{DESTDIR}\${prefix}/${CMAKE_INSTALL_DATAROOTDIR}/vulkan/icd.d/mosaic_icd.x86_64.json\"
\"{
    \\\"file_format_version\\\": \\\"1.0.0\\\",
    \\\"ICD\\\": {
        \\\"library_path\\\": \\\"\${prefix}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:mosaic_icd>\\\",
        \\\"api_version\\\": \\\"1.3.${MOSAIC_VK_HEADER_VERSION}\\\"
    }
}
\")
  message(STATUS \"Installing: \$ENV{DESTDIR}\${prefix}/${CMAKE_INSTALL_DATAROOTDIR}/vulkan/icd.d/mosaic_icd.x86_64.json\")
")
