# Shared build helpers: warnings, tests that report skips honestly.

function(proprio_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Wold-style-cast>)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports impossible std::string memcpy overlaps at -O2/-O3 (GCC bug 105329).
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
  endif()
  if(PROPRIO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# proprio_add_gtest(NAME <exe> SOURCES <...> LIBS <...>)
# A test that calls GTEST_SKIP() is reported by ctest as "Skipped", never as passed.
function(proprio_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  # The header-only helpers of tests/common (proprio_test/worst.hpp) for every test.
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${T_NAME} PRIVATE
    PROPRIO_SHARED_DIR="${PROPRIO_SHARED_DIR}"
    PROPRIO_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    PROPRIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  proprio_warnings(${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}"
               SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

# A module whose folder has no sources yet still gets a (empty) target, so the layout
# can be configured while a module is being written.
function(proprio_module_sources out_var)
  if(NOT ${out_var})
    set(stub ${CMAKE_CURRENT_BINARY_DIR}/empty_module.cpp)
    file(WRITE ${stub} "namespace { [[maybe_unused]] int empty_module; }\n")
    set(${out_var} ${stub} PARENT_SCOPE)
  endif()
endfunction()
