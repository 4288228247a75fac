# GoogleTest suites under ctest. API tests go through the real Vulkan loader with
# VK_ICD_FILENAMES pointing at the build tree's manifest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(MOSAIC_ICD_JSON ${PROJECT_BINARY_DIR}/mosaic_icd.x86_64.json)

# mosaic_add_test(NAME name SOURCES ... LIBS ... [LABELS ...])
function(mosaic_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${T_NAME} PRIVATE MOSAIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               MOSAIC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${T_NAME}
    # One variable only: gtest_discover_tests does not carry a list of them.
    PROPERTIES ENVIRONMENT "VK_ICD_FILENAMES=${MOSAIC_ICD_JSON}"
               # Without the on-disk shader cache every compile is one (tests count them) and no
               # test reads what an earlier run left; compiler_disk_cache_test turns it on itself.
               ENVIRONMENT_MODIFICATION "MOSAIC_SHADER_CACHE_DISABLE=set:1"
               LABELS "${T_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(raster)
add_subdirectory(compiler)
add_subdirectory(api)
add_subdirectory(cts)
add_subdirectory(render)
add_subdirectory(stress)
add_subdirectory(wsi)
