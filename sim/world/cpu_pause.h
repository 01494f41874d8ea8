// sim/world/cpu_pause.h — the spin-wait hint of the thread hand-offs
// (sim/world/worker_pool.cpp, VecEnv's send / recv): on x86 the PAUSE
// instruction, which keeps a spinning core from flooding the memory system and
// lets its hyperthread sibling run; elsewhere nothing.
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace skyisle::sim {

inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace skyisle::sim
