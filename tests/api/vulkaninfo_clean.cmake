# Runs vulkaninfo (full output) on Mosaic, without and with the validation layer,
# and fails on any error or validation message.
find_program(VULKANINFO vulkaninfo REQUIRED)
string(RANDOM LENGTH 8 suffix)
set(runtime_dir "/tmp/mosaic-xdg-${suffix}")
file(MAKE_DIRECTORY ${runtime_dir})
foreach(layers "" "VK_LAYER_KHRONOS_validation")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
            VK_ICD_FILENAMES=${ICD} XDG_RUNTIME_DIR=${runtime_dir} VK_INSTANCE_LAYERS=${layers}
            VK_LOADER_DEBUG=error ${VULKANINFO}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vulkaninfo (layers: '${layers}') exited with ${rc}:\n${err}")
  endif()
  if(NOT out MATCHES "deviceName[ \t]*= Mosaic")
    message(FATAL_ERROR "vulkaninfo does not show the Mosaic device:\n${out}")
  endif()
  set(all "${out}\n${err}")
  string(REGEX MATCHALL "[^\n]*(ERROR|[Ee]rror|VUID-|Validation Error)[^\n]*" bad "${all}")
  # The loader's own notice about the layer variable is not an error.
  list(FILTER bad EXCLUDE REGEX "env var 'VK_INSTANCE_LAYERS'")
  if(bad)
    message(FATAL_ERROR "vulkaninfo (layers: '${layers}') printed errors:\n${bad}")
  endif()
endforeach()
file(REMOVE_RECURSE ${runtime_dir})
message(STATUS "vulkaninfo ran clean on Mosaic")
