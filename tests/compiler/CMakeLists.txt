# Tests of this layer; see tests/CMakeLists.txt for mosaic_add_test.
