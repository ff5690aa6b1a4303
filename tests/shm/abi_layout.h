/* Shared between abi_layout_c.c (compiled as C) and abi_test.cpp (C++). */
#ifndef PROPRIO_TEST_ABI_LAYOUT_H
#define PROPRIO_TEST_ABI_LAYOUT_H
#include <stddef.h>
#ifdef __cplusplus
extern "C" {
#endif
typedef struct abi_entry {
  const char* what;
  size_t value;
} abi_entry;
extern const abi_entry proprio_abi_c_entries[];
extern const size_t proprio_abi_c_entry_count;
#ifdef __cplusplus
}
#endif
#endif
