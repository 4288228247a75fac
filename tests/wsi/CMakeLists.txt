# Window-system integration: swapchains on headless surfaces (no window system).
mosaic_add_test(NAME wsi_headless_test SOURCES headless_swapchain_test.cpp LIBS mosaic_vk_fixture)
add_dependencies(wsi_headless_test mosaic_icd)

# Presenting to X11 windows on a private Xvfb that the test starts (it skips
# itself where there is no Xvfb). The test links the X libraries; Mosaic does not.
find_library(MOSAIC_XCB_LIB xcb)
find_library(MOSAIC_X11_LIB X11)
find_library(MOSAIC_X11_XCB_LIB X11-xcb)
if(MOSAIC_XCB_LIB AND MOSAIC_X11_LIB AND MOSAIC_X11_XCB_LIB)
  mosaic_add_test(NAME wsi_x11_test SOURCES x11_present_test.cpp
                  LIBS mosaic_vk_fixture ${MOSAIC_XCB_LIB} ${MOSAIC_X11_LIB} ${MOSAIC_X11_XCB_LIB})
  add_dependencies(wsi_x11_test mosaic_icd)
endif()

# Real samples from Debian's vulkan-tools, Mosaic vs lavapipe, frame 10 of 12 (500x500)
# (the cube turns by a fixed angle per frame, so frame 10 is the same picture on
# both). RMSE tolerance 2.0 of 255: rasterization and filtering rounding differ
# slightly at edges; a wrong texture, depth test or transform is far above it.
# Needs xvfb-run and the sample; not under the sanitizers (the samples are not
# built with them, so they cannot load a sanitized ICD). Not --width/--height:
# vkcubepp 1.3.239 then makes a window that does not exist (on lavapipe too).
find_program(MOSAIC_XVFB_RUN xvfb-run)
foreach(sample vkcube vkcubepp)
  find_program(MOSAIC_${sample} ${sample})
  if(MOSAIC_XVFB_RUN AND MOSAIC_${sample})
    add_test(NAME wsi_${sample}_compare
      COMMAND ${CMAKE_COMMAND} -DCOMPARE=${PROJECT_SOURCE_DIR}/tools/mosaic-compare -DBUILD=${PROJECT_BINARY_DIR}
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${sample}_compare -DFRAME=10 -DMAX_RMSE=2.0
              "-DPROGRAM=${MOSAIC_${sample}} --c 12 --present_mode 1"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/sample_compare.cmake)
    set_tests_properties(wsi_${sample}_compare PROPERTIES LABELS "no-sanitize;x11" TIMEOUT 300)
  endif()
endforeach()

# A third real program: vkd3d-gears (tests/wsi/gears_compare.cmake says how).
find_program(MOSAIC_VKD3D_GEARS vkd3d-gears)
if(MOSAIC_XVFB_RUN AND MOSAIC_VKD3D_GEARS)
  add_test(NAME wsi_vkd3d_gears_compare
    COMMAND ${CMAKE_COMMAND} -DCOMPARE=${PROJECT_SOURCE_DIR}/tools/mosaic-compare -DBUILD=${PROJECT_BINARY_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/vkd3d_gears_compare -DPROGRAM=${MOSAIC_VKD3D_GEARS}
            -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/gear_colours.py -P ${CMAKE_CURRENT_SOURCE_DIR}/gears_compare.cmake)
  set_tests_properties(wsi_vkd3d_gears_compare PROPERTIES LABELS "no-sanitize;x11" TIMEOUT 300)
endif()

# vulkaninfo's surface section, under Xvfb.
if(MOSAIC_XVFB_RUN)
  add_test(NAME wsi_vulkaninfo_x11
    COMMAND ${CMAKE_COMMAND} -DICD=${MOSAIC_ICD_JSON} -P ${CMAKE_CURRENT_SOURCE_DIR}/vulkaninfo_x11.cmake)
  set_tests_properties(wsi_vulkaninfo_x11 PROPERTIES LABELS "no-sanitize;x11")
endif()

add_test(NAME wsi_no_x_link_dependency
  COMMAND ${CMAKE_COMMAND} -DICD_LIB=$<TARGET_FILE:mosaic_icd> -P ${CMAKE_CURRENT_SOURCE_DIR}/no_x_link.cmake)

# Presenting to Wayland surfaces on a private headless weston that the test
# starts (it skips itself where there is no weston). The test links
# libwayland-client and the xdg-shell code wayland-scanner generates; Mosaic
# does neither.
find_program(MOSAIC_WAYLAND_SCANNER wayland-scanner)
find_library(MOSAIC_WAYLAND_CLIENT_LIB wayland-client)
find_file(MOSAIC_XDG_SHELL_XML xdg-shell.xml PATHS /usr/share/wayland-protocols/stable/xdg-shell NO_DEFAULT_PATH)
if(MOSAIC_WAYLAND_SCANNER AND MOSAIC_WAYLAND_CLIENT_LIB AND MOSAIC_XDG_SHELL_XML)
  set(xdg_dir ${CMAKE_CURRENT_BINARY_DIR}/xdg-shell)
  add_custom_command(
    OUTPUT ${xdg_dir}/xdg-shell-client-protocol.h ${xdg_dir}/xdg-shell-protocol.c
    COMMAND ${CMAKE_COMMAND} -E make_directory ${xdg_dir}
    COMMAND ${MOSAIC_WAYLAND_SCANNER} client-header ${MOSAIC_XDG_SHELL_XML} ${xdg_dir}/xdg-shell-client-protocol.h
    COMMAND ${MOSAIC_WAYLAND_SCANNER} private-code ${MOSAIC_XDG_SHELL_XML} ${xdg_dir}/xdg-shell-protocol.c
    DEPENDS ${MOSAIC_XDG_SHELL_XML}
    COMMENT "Generating the xdg-shell client code")
  mosaic_add_test(NAME wsi_wayland_test SOURCES wayland_present_test.cpp ${xdg_dir}/xdg-shell-protocol.c
                  LIBS mosaic_vk_fixture mosaic_imagediff ${MOSAIC_WAYLAND_CLIENT_LIB})
  target_include_directories(wsi_wayland_test PRIVATE ${xdg_dir})
  add_dependencies(wsi_wayland_test mosaic_icd)
endif()

# vkcube-wayland on a private headless weston (tests/wsi/with_weston.sh; skipped
# without weston): 60 frames on Mosaic with the validation layer, and frame 10 of
# 12 compared with lavapipe's like the X11 vkcube (same RMSE tolerance).
find_program(MOSAIC_vkcube_wayland vkcube-wayland)
if(MOSAIC_vkcube_wayland)
  add_test(NAME wsi_vkcube_wayland
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_weston.sh ${CMAKE_COMMAND} -DICD=${MOSAIC_ICD_JSON}
            -DPROGRAM=${MOSAIC_vkcube_wayland} -DFRAMES=60 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/vkcube_wayland.log
            -P ${CMAKE_CURRENT_SOURCE_DIR}/vkcube_wayland.cmake)
  add_test(NAME wsi_vkcube_wayland_compare
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_weston.sh ${CMAKE_COMMAND} -DCOMPARE=${PROJECT_SOURCE_DIR}/tools/mosaic-compare
            -DBUILD=${PROJECT_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/vkcube_wayland_compare -DFRAME=10
            -DMAX_RMSE=2.0 -DWAYLAND=ON "-DPROGRAM=${MOSAIC_vkcube_wayland} --c 12 --present_mode 1"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/sample_compare.cmake)
  set_tests_properties(wsi_vkcube_wayland wsi_vkcube_wayland_compare PROPERTIES
    LABELS "no-sanitize;wayland" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
