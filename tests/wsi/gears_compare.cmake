# vkd3d-gears (Debian's vkd3d-demos: Direct3D 12 on Vulkan through vkd3d, a
# program no one here wrote) on Mosaic and on lavapipe with tools/mosaic-compare,
# frame 20 of 24. The gears turn with wall-clock time, so the frames are not
# compared pixel by pixel: gear_colours.py compares the area of each gear (10%).
# Not with the validation layer: vkd3d 1.6 itself chains a feature struct of an
# extension it does not enable, which the layer reports on every driver.
# -DCOMPARE=tools/mosaic-compare -DBUILD=<build> -DOUT=<dir> -DPROGRAM=<vkd3d-gears> -DCHECK=<gear_colours.py>
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=VK_INSTANCE_LAYERS
          MOSAIC_BUILD_DIR=${BUILD} ${COMPARE} --frame 20 --exit-after 24 --out ${OUT} -- ${PROGRAM}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)  # 1: the frames differ, as they must
  message(FATAL_ERROR "mosaic-compare exited with ${rc}:\n${out}\n${err}")
endif()
execute_process(COMMAND python3 ${CHECK} ${OUT}/mosaic.png ${OUT}/lavapipe.png 0.1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the gears differ:\n${out}\n${err}")
endif()
