// Optional real-time scheduling of the hot threads ([solver] realtime = true): SCHED_FIFO at
// the configured priority when RLIMIT_RTPRIO or CAP_SYS_NICE permits it.
#pragma once

#include <string>

namespace proprio::daemon {

// Applies SCHED_FIFO `priority` (1..99) to the calling thread. False with a one-line reason.
bool make_thread_realtime(int priority, std::string& error) noexcept;

}  // namespace proprio::daemon
