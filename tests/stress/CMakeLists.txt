# The numerical stress suite (issue 7). Bounded by default; MOSAIC_STRESS_SEEDS=N
# in the environment runs longer, MOSAIC_STRESS_SEED=S replays one seed.
mosaic_add_test(NAME stress_tests
  SOURCES clip_test.cpp mesh_test.cpp nonfinite_test.cpp
  LIBS mosaic_raster
  LABELS stress)
