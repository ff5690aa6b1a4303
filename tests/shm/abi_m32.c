/* Compiled with -m32 (and natively) by ctest: the static asserts inside shm.h must hold on
 * i386 too, where uint64_t fields would otherwise be 4-aligned. */
#include <proprio/shm.h>

_Static_assert(_Alignof(proprio_shm_frame) == 8, "frames are 8-aligned on every ABI");
_Static_assert(sizeof(void*) == 4 || sizeof(void*) == 8, "32- or 64-bit");

int proprio_shm_abi_m32_probe(void);
int proprio_shm_abi_m32_probe(void) { return (int)sizeof(proprio_shm_slot); }
