# The shared-memory contract: ABI layout (C and C++ views, -m32), the ring under a
# multi-process fuzz, and the writer's lifecycle (restart, crash, bad segments).
add_library(shm_test_support STATIC test_segment.cpp abi_layout_c.c)
target_link_libraries(shm_test_support PUBLIC proprio_daemon_core proprio_shm proprio_test_support GTest::gtest)
proprio_warnings(shm_test_support)

proprio_add_gtest(NAME shm_abi_test SOURCES abi_test.cpp LIBS shm_test_support)
proprio_add_gtest(NAME shm_ring_test SOURCES ring_fuzz_test.cpp LIBS shm_test_support TIMEOUT 300)
proprio_add_gtest(NAME shm_lifecycle_test SOURCES lifecycle_test.cpp LIBS shm_test_support)

if(CMAKE_C_COMPILER_ID STREQUAL "GNU" OR CMAKE_C_COMPILER_ID STREQUAL "Clang")
  # The header must also compile for 32-bit readers with the same offsets (asserted inside).
  add_test(NAME shm_header_compiles_as_c_m32
    COMMAND ${CMAKE_C_COMPILER} -std=c11 -m32 -Wall -Wextra -Wpedantic -Werror -fsyntax-only
            -I${PROJECT_SOURCE_DIR}/shm_api/include ${CMAKE_CURRENT_SOURCE_DIR}/abi_m32.c)
  add_test(NAME shm_header_compiles_as_c11
    COMMAND ${CMAKE_C_COMPILER} -std=c11 -Wall -Wextra -Wpedantic -Werror -fsyntax-only
            -I${PROJECT_SOURCE_DIR}/shm_api/include ${CMAKE_CURRENT_SOURCE_DIR}/abi_m32.c)
  set_tests_properties(shm_header_compiles_as_c_m32 shm_header_compiles_as_c11 PROPERTIES LABELS unit)
endif()
