# Interoperability with other programs' readers: a `proprio record` BVH imported by Blender
# (headless, stock importer). Reuses the control tests' propriod child process (Daemon).
# Reported as SKIPPED, never passed, when blender is not installed.
proprio_add_gtest(NAME interop_blender_test
  SOURCES blender_bvh_test.cpp ${PROJECT_SOURCE_DIR}/tests/daemon_control/daemon_process.cpp
  LIBS proprio_daemon_core proprio_ik proprio_drivers proprio_test_support nlohmann_json::nlohmann_json
  TIMEOUT 900 LABELS "e2e")
target_include_directories(interop_blender_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon_control)
add_dependencies(interop_blender_test propriod proprio)
