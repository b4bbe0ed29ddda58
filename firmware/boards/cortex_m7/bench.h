// Markers for the instruction counter (bench/m7/insn_count.h, `nnfc bench m7`): it counts instructions
// from the entry of bench_begin() to the entry of bench_end(). Call them around the code to measure, and
// once around nothing to get the overhead to subtract.
#pragma once

extern "C" {
void bench_begin();
void bench_end();
}
