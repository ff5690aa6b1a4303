/* Shared between abi_layout_c.c (compiled as C) and abi_test.cpp (C++). */
#ifndef PROPRIO_TEST_ABI_LAYOUT_H
#define PROPRIO_TEST_ABI_LAYOUT_H
#include <stddef.h>
#ifdef __cplusplus
extern "C" {
#endif
/* Every size and every field offset of the contract, one list for both views so that neither
 * can leave a field out. ENTRY(type, field) and SIZE(type) each expand to one initialiser and
 * its comma. A field added to shm.h must be added here by hand (nothing enumerates a struct). */
#define PROPRIO_ABI_LAYOUT(ENTRY, SIZE) \
  SIZE(proprio_shm_pose) \
  ENTRY(proprio_shm_pose, position_m) \
  ENTRY(proprio_shm_pose, flags) \
  ENTRY(proprio_shm_pose, orientation_xyzw) \
  SIZE(proprio_shm_device) \
  ENTRY(proprio_shm_device, pose) \
  ENTRY(proprio_shm_device, linear_velocity_mps) \
  ENTRY(proprio_shm_device, status) \
  ENTRY(proprio_shm_device, angular_velocity_radps) \
  ENTRY(proprio_shm_device, battery) \
  ENTRY(proprio_shm_device, buttons) \
  ENTRY(proprio_shm_device, topology_index) \
  ENTRY(proprio_shm_device, axes) \
  ENTRY(proprio_shm_device, sample_time_ns) \
  ENTRY(proprio_shm_device, reserved) \
  SIZE(proprio_shm_header) \
  ENTRY(proprio_shm_header, magic) \
  ENTRY(proprio_shm_header, abi_major) \
  ENTRY(proprio_shm_header, abi_minor) \
  ENTRY(proprio_shm_header, header_size) \
  ENTRY(proprio_shm_header, total_size) \
  ENTRY(proprio_shm_header, topology_offset) \
  ENTRY(proprio_shm_header, topology_size) \
  ENTRY(proprio_shm_header, slots_offset) \
  ENTRY(proprio_shm_header, slot_size) \
  ENTRY(proprio_shm_header, slot_count) \
  ENTRY(proprio_shm_header, joint_count) \
  ENTRY(proprio_shm_header, device_count) \
  ENTRY(proprio_shm_header, clock_id) \
  ENTRY(proprio_shm_header, axis_convention) \
  ENTRY(proprio_shm_header, publish_rate_hz) \
  ENTRY(proprio_shm_header, generation) \
  ENTRY(proprio_shm_header, writer_pid) \
  ENTRY(proprio_shm_header, state) \
  ENTRY(proprio_shm_header, reserved0) \
  ENTRY(proprio_shm_header, write_index) \
  ENTRY(proprio_shm_header, reserved1) \
  ENTRY(proprio_shm_header, heartbeat_ns) \
  ENTRY(proprio_shm_header, reserved2) \
  ENTRY(proprio_shm_header, reserved3) \
  SIZE(proprio_shm_bone) \
  ENTRY(proprio_shm_bone, name) \
  ENTRY(proprio_shm_bone, parent) \
  ENTRY(proprio_shm_bone, openxr_joint) \
  ENTRY(proprio_shm_bone, rest_local) \
  ENTRY(proprio_shm_bone, rest_model) \
  ENTRY(proprio_shm_bone, reserved) \
  SIZE(proprio_shm_device_info) \
  ENTRY(proprio_shm_device_info, name) \
  ENTRY(proprio_shm_device_info, product) \
  ENTRY(proprio_shm_device_info, serial) \
  ENTRY(proprio_shm_device_info, vid) \
  ENTRY(proprio_shm_device_info, pid) \
  ENTRY(proprio_shm_device_info, role) \
  ENTRY(proprio_shm_device_info, flags) \
  ENTRY(proprio_shm_device_info, reserved) \
  SIZE(proprio_shm_topology) \
  ENTRY(proprio_shm_topology, seq) \
  ENTRY(proprio_shm_topology, layout_version) \
  ENTRY(proprio_shm_topology, bone_count) \
  ENTRY(proprio_shm_topology, device_count) \
  ENTRY(proprio_shm_topology, height_m) \
  ENTRY(proprio_shm_topology, arm_span_m) \
  ENTRY(proprio_shm_topology, calibrated) \
  ENTRY(proprio_shm_topology, calibrated_at_ns) \
  ENTRY(proprio_shm_topology, reserved0) \
  ENTRY(proprio_shm_topology, bones) \
  ENTRY(proprio_shm_topology, devices) \
  SIZE(proprio_shm_frame) \
  ENTRY(proprio_shm_frame, frame_number) \
  ENTRY(proprio_shm_frame, sample_time_ns) \
  ENTRY(proprio_shm_frame, publish_time_ns) \
  ENTRY(proprio_shm_frame, joint_count) \
  ENTRY(proprio_shm_frame, device_count) \
  ENTRY(proprio_shm_frame, frame_flags) \
  ENTRY(proprio_shm_frame, posture_state) \
  ENTRY(proprio_shm_frame, posture_confidence) \
  ENTRY(proprio_shm_frame, locomotion_flags) \
  ENTRY(proprio_shm_frame, arc_point_count) \
  ENTRY(proprio_shm_frame, reserved0) \
  ENTRY(proprio_shm_frame, source_frame) \
  ENTRY(proprio_shm_frame, reserved1) \
  ENTRY(proprio_shm_frame, world_offset) \
  ENTRY(proprio_shm_frame, teleport_target) \
  ENTRY(proprio_shm_frame, joints) \
  ENTRY(proprio_shm_frame, devices) \
  ENTRY(proprio_shm_frame, arc_points_m) \
  SIZE(proprio_shm_slot) \
  ENTRY(proprio_shm_slot, seq) \
  ENTRY(proprio_shm_slot, reserved) \
  ENTRY(proprio_shm_slot, frame) \
  ENTRY(proprio_shm_slot, reserved_tail)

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
