/* The C compiler's view of the layout, for comparison with the C++ view in abi_test.cpp. */
#include <stddef.h>

#include <proprio/shm.h>

#include "abi_layout.h"

#define ENTRY(type, field) {#type "." #field, offsetof(type, field)}
#define SIZE(type) {"sizeof " #type, sizeof(type)}

const abi_entry proprio_abi_c_entries[] = {
    SIZE(proprio_shm_header), SIZE(proprio_shm_topology), SIZE(proprio_shm_slot),
    SIZE(proprio_shm_frame), SIZE(proprio_shm_pose), SIZE(proprio_shm_device),
    SIZE(proprio_shm_bone), SIZE(proprio_shm_device_info),
    ENTRY(proprio_shm_header, generation), ENTRY(proprio_shm_header, writer_pid),
    ENTRY(proprio_shm_header, state), ENTRY(proprio_shm_header, write_index),
    ENTRY(proprio_shm_header, heartbeat_ns), ENTRY(proprio_shm_topology, bones),
    ENTRY(proprio_shm_topology, devices), ENTRY(proprio_shm_frame, joints),
    ENTRY(proprio_shm_frame, devices), ENTRY(proprio_shm_frame, arc_points_m),
    ENTRY(proprio_shm_slot, frame), ENTRY(proprio_shm_device, sample_time_ns),
    ENTRY(proprio_shm_bone, rest_model), ENTRY(proprio_shm_device_info, role),
};
const size_t proprio_abi_c_entry_count = sizeof proprio_abi_c_entries / sizeof proprio_abi_c_entries[0];
