# Tests of the conformance runner (cts-subset/) and, for now, of tools/.

# cts-subset's own logic, on synthetic logs and a fake deqp-vk: needs nothing
# outside the repository.
add_test(NAME cts_subset_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest test_qpa test_results test_runner
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# On the real deqp log and results in shared/cts; exits 77 (skipped) when
# shared/ is not beside the repository and MOSAIC_SHARED_DIR is not set.
add_test(NAME cts_subset_shared_tests
  COMMAND ${Python3_EXECUTABLE} test_shared_data.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cts_subset_tests cts_subset_shared_tests PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
  LABELS cts
  TIMEOUT 300)
set_tests_properties(cts_subset_shared_tests PROPERTIES SKIP_RETURN_CODE 77)

# tools/ tests live in tests/tools; registered here so that tests/CMakeLists.txt
# need not change. If tests/CMakeLists.txt gets add_subdirectory(tools), drop this.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools ${PROJECT_BINARY_DIR}/tests/tools)
