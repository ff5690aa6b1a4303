#include "proprio/daemon/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace proprio::daemon {

bool make_thread_realtime(int priority, std::string& error) noexcept {
  sched_param param{};
  param.sched_priority = priority < 1 ? 1 : (priority > 99 ? 99 : priority);
  const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) return true;
  try {
    error = std::string("SCHED_FIFO ") + std::to_string(param.sched_priority) + " not permitted (" +
            std::strerror(rc) + "; needs LimitRTPRIO= or CAP_SYS_NICE)";
  } catch (...) {
  }
  return false;
}

}  // namespace proprio::daemon
