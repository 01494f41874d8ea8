# rl/ — the learner (issue 3). Depends on Eigen and on sim's environment interface
# only (ARCHITECTURE.md); never on GL or ImGui. Explicit source lists, one block
# per engineer so parallel work does not collide.

# Numerical core: MLP, Adam, Gumbel-softmax heads, sum tree, PER, n-step, safetensors.
set(RL_CORE_SOURCES
  mlp.cpp
  adam.cpp
  gumbel_softmax.cpp
  sum_tree.cpp
  prioritized_replay.cpp
  nstep.cpp
  safetensors.cpp
  float16.cpp
)

# Trainer: MADDPG, behaviour cloning, training loop, config, env adapter.
set(RL_TRAINER_SOURCES
  train_config.cpp
  env_adapter.cpp
  worker_pool.cpp
  maddpg.cpp
  actor_policy.cpp
  behaviour_cloning.cpp
  checkpoint.cpp
  replay_state_io.cpp
  trainer.cpp
)

add_library(skyisle_rl STATIC ${RL_CORE_SOURCES} ${RL_TRAINER_SOURCES})
target_compile_options(skyisle_rl PRIVATE ${SKYISLE_WARNINGS})
# Eigen's GEMM kernels are the hot path of the update (SPEC 7: >= 3x PyTorch CPU);
# AVX2/FMA roughly doubles them, F16C converts replay observations. PUBLIC, so
# every translation unit that instantiates Eigen templates next to rl/ is compiled
# the same way (no ODR mix of AVX and SSE instantiations or alignments). Not
# -march=native: GCC 12 warns inside Eigen's AVX-512 kernels, and AVX2 is the
# common denominator of x86-64 machines of the last decade.
option(SKYISLE_RL_AVX2 "Compile rl/ with AVX2, FMA and F16C" ON)
if(SKYISLE_RL_AVX2)
  target_compile_options(skyisle_rl PUBLIC -mavx2 -mfma -mf16c)
endif()
# Eigen packs GEMM operands into a temporary block: heap-allocated above
# EIGEN_STACK_ALLOCATION_LIMIT (128 KB), on the stack (alloca) below it. The 10v10
# critic at batch 256 needs ~0.5 MB, so without this every forward/backward would
# malloc (tests/rl/test_mlp.cpp counts). 2 MB fits the 8 MB default thread stack.
target_compile_definitions(skyisle_rl PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=2097152)
target_link_libraries(skyisle_rl PUBLIC skyisle_sim Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
