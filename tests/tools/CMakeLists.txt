# Tests of tools/: the image diff library and its command.
# (Registered from tests/cts/CMakeLists.txt until tests/CMakeLists.txt adds it.)
find_package(ZLIB REQUIRED)  # the PNG tests build their files with zlib directly

mosaic_add_test(NAME imagediff_tests
  SOURCES compare_test.cpp png_test.cpp cli_test.cpp
  LIBS mosaic_imagediff ZLIB::ZLIB
  LABELS tools)
target_compile_definitions(imagediff_tests PRIVATE MOSAIC_IMAGEDIFF_CLI="$<TARGET_FILE:mosaic-imagediff>")
add_dependencies(imagediff_tests mosaic-imagediff)

# mosaic-bench end to end (child processes, both drivers, JSON, charts).
add_test(NAME mosaic_bench_check
  COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:mosaic-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_check.cmake)
set_tests_properties(mosaic_bench_check PROPERTIES LABELS "tools;no-sanitize" TIMEOUT 400)
