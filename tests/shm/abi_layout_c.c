/* The C compiler's view of the layout, for comparison with the C++ view in abi_test.cpp. */
#include <stddef.h>

#include <proprio/shm.h>

#include "abi_layout.h"

#define ENTRY(type, field) {#type "." #field, offsetof(type, field)},
#define SIZE(type) {"sizeof " #type, sizeof(type)},

const abi_entry proprio_abi_c_entries[] = {PROPRIO_ABI_LAYOUT(ENTRY, SIZE)};
const size_t proprio_abi_c_entry_count = sizeof proprio_abi_c_entries / sizeof proprio_abi_c_entries[0];
