#include "bench.h"

// noipa: never inlined, cloned or merged with each other (identical-code folding would give both
// markers one address); the bodies also differ for the same reason.
extern "C" __attribute__((noipa, used)) void bench_begin() { asm volatile("" ::: "memory"); }
extern "C" __attribute__((noipa, used)) void bench_end() { asm volatile("nop" ::: "memory"); }
