// proprio_bench entry point: the cases live in bench_*.cpp next to this file.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
