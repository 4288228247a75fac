# vkcube-wayland (Debian's vulkan-tools) for FRAMES frames on Mosaic with the
# validation layer, on the headless weston that with_weston.sh started: fails on
# a non-zero exit or any validation message.
# -DICD=<mosaic manifest> -DPROGRAM=<vkcube-wayland> -DFRAMES=N -DOUT=<log file>
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env VK_ICD_FILENAMES=${ICD} VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
          NODEVICE_SELECT=1 ${PROGRAM} --c ${FRAMES}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
file(WRITE ${OUT} "${out}\n${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} --c ${FRAMES} exited with ${rc}:\n${out}\n${err}")
endif()
string(REGEX MATCHALL "[^\n]*(VUID-|Validation Error|UNASSIGNED-)[^\n]*" bad "${out}\n${err}")
if(bad)
  message(FATAL_ERROR "validation errors:\n${bad}")
endif()
if(NOT "${out}${err}" MATCHES "Selected GPU 0: Mosaic")
  message(FATAL_ERROR "${PROGRAM} did not run on Mosaic:\n${out}")
endif()
