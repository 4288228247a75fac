# Runs a sample (vkcube, vkcubepp, ...) with tools/mosaic-compare on Mosaic and on
# lavapipe under its own Xvfb (or Wayland compositor), with the validation layer on, and fails when a run
# fails, frame FRAME differs by more than RMSE MAX_RMSE (0..255 scale, RGB), or
# either run prints a validation error.
# -DCOMPARE=tools/mosaic-compare -DBUILD=<build> -DOUT=<dir> -DFRAME=N -DMAX_RMSE=X -DPROGRAM="prog args"
# -DWAYLAND=ON: a Wayland sample, run on the compositor in WAYLAND_DISPLAY
# (tests/wsi/with_weston.sh) instead of an Xvfb.
separate_arguments(program UNIX_COMMAND "${PROGRAM}")
set(unset --unset=WAYLAND_DISPLAY)
if(WAYLAND)
  set(unset "")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY ${unset}
          MOSAIC_BUILD_DIR=${BUILD} VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
          ${COMPARE} --frame ${FRAME} --out ${OUT} --max-rmse ${MAX_RMSE} -- ${program}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mosaic-compare exited with ${rc}:\n${out}\n${err}")
endif()
foreach(driver mosaic lavapipe)
  file(READ ${OUT}/${driver}.log log)
  string(REGEX MATCHALL "[^\n]*(VUID-|Validation Error|UNASSIGNED-)[^\n]*" bad "${log}")
  if(bad)
    message(FATAL_ERROR "validation errors on ${driver}:\n${bad}")
  endif()
endforeach()
