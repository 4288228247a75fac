# vulkaninfo (full output) on Mosaic under its own Xvfb, with the validation
# layer: the "Presentable Surfaces" section must show Mosaic's xcb and xlib
# surfaces, and nothing may print an error.
string(RANDOM LENGTH 8 suffix)
set(runtime_dir "/tmp/mosaic-xdg-${suffix}")
file(MAKE_DIRECTORY ${runtime_dir})
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
          VK_ICD_FILENAMES=${ICD} XDG_RUNTIME_DIR=${runtime_dir} VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
          NODEVICE_SELECT=1 xvfb-run -a -s "-screen 0 640x480x24" vulkaninfo
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${runtime_dir})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vulkaninfo under Xvfb exited with ${rc}:\n${out}\n${err}")
endif()
if(NOT out MATCHES "Presentable Surfaces:[^\n]*\n=+\nGPU id : 0 \\(Mosaic[^\n]*\n[ \t]*Surface types: count = 2\n[ \t]*VK_KHR_xcb_surface\n[ \t]*VK_KHR_xlib_surface")
  message(FATAL_ERROR "vulkaninfo shows no Mosaic xcb/xlib surfaces:\n${out}")
endif()
string(REGEX MATCHALL "[^\n]*(ERROR|[Ee]rror|VUID-|Validation Error)[^\n]*" bad "${out}\n${err}")
list(FILTER bad EXCLUDE REGEX "env var 'VK_INSTANCE_LAYERS'")
if(bad)
  message(FATAL_ERROR "vulkaninfo under Xvfb printed errors:\n${bad}")
endif()
