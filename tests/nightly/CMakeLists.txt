# Long-running checks, not in the default suite (scripts/test runs ctest -LE nightly):
# ctest -L nightly. PROPRIO_SOAK_SECONDS shortens the soak (default 600 s).
proprio_add_gtest(NAME nightly_soak_test SOURCES soak_test.cpp
  LIBS proprio_daemon_core proprio_shm proprio_test_support TIMEOUT 1200 LABELS nightly)
add_dependencies(nightly_soak_test propriod)
