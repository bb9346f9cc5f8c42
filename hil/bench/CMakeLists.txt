# sov-bench: the whole pipeline on a simulated walk, per-stage timings and memory (issue 3 part 5).
sov_add_executable(sov-bench
  SOURCES sov_bench_main.cpp process_memory.cpp
  DEPS sov_replay sov_sim sov_eval sov_common)
# sov-bench-belt: the belt link's encode-and-send latency and bandwidth on scene frames (issue 5).
sov_add_executable(sov-bench-belt
  SOURCES sov_bench_belt_main.cpp
  DEPS sov_belt_output sov_eval sov_scene sov_common)
