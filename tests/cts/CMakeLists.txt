# Tests of the conformance runner (cts-subset/) and, for now, of tools/.

# tools/ tests live in tests/tools; registered here so that tests/CMakeLists.txt
# need not change. If tests/CMakeLists.txt gets add_subdirectory(tools), drop this.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools ${PROJECT_BINARY_DIR}/tests/tools)
