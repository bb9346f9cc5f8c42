# sov-bench: the whole pipeline on a simulated walk, per-stage timings and memory (issue 3 part 5).
sov_add_executable(sov-bench
  SOURCES sov_bench_main.cpp process_memory.cpp
  DEPS sov_replay sov_sim sov_eval sov_common)

# sov-belt-bench: encode-and-send latency per belt frame on each host transport (issue 5).
sov_add_executable(sov-belt-bench
  SOURCES belt_bench_main.cpp
  DEPS sov_belt_link sov_eval sov_common)

# sov-bench-belt-output: the daemon side (scene model -> SceneEncoder -> BeltLink) on scene files:
# latency per scene, bytes per frame, frames per second and bus loads (issue 5).
sov_add_executable(sov-bench-belt-output
  SOURCES sov_bench_belt_output_main.cpp
  DEPS sov_belt_output sov_eval sov_scene sov_common)

# sov-audio-bench: audio rendering CPU share of one core for N sources, ALSA latency (issue 6).
sov_add_executable(sov-audio-bench
  SOURCES audio_bench_main.cpp
  DEPS sov_audio sov_common)
