// Opening the ring from the CLI: waits for a writer that is still starting, and turns
// every failure into the reader library's one-line explanation.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "proprio/shm.h"

namespace proprio::cli {

// Retries ENOENT (no writer yet) until wait_s elapses; other errors return at once.
inline proprio_shm_reader* open_ring(const std::string& name, double wait_s, std::string& error) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  char err[512] = {};
  for (;;) {
    proprio_shm_reader* r = nullptr;
    const proprio_shm_status st = proprio_shm_open(name.c_str(), &r, err, sizeof err);
    if (st == PROPRIO_SHM_OK) return r;
    if (st != PROPRIO_SHM_ENOENT || std::chrono::steady_clock::now() >= deadline) {
      error = err;
      return nullptr;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

inline const char* posture_name(std::uint32_t state) {
  switch (state) {
    case PROPRIO_SHM_POSTURE_STAND: return "stand";
    case PROPRIO_SHM_POSTURE_CROUCH: return "crouch";
    case PROPRIO_SHM_POSTURE_LEAN: return "lean";
    case PROPRIO_SHM_POSTURE_STEP: return "step";
  }
  return "?";
}

}  // namespace proprio::cli
