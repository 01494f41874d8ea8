# rl/ — the learner. Depends on Eigen and on sim's environment interface
# only; never on GL or ImGui. Explicit source lists, one block
# per engineer so parallel work does not collide.

# Numerical core: MLP, Adam, Gumbel-softmax heads, sum tree, PER, n-step, safetensors.
set(RL_CORE_SOURCES
  network.cpp
  flat_params_network.cpp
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
  entity_net.cpp
  maddpg.cpp
  actor_policy.cpp
  behaviour_cloning.cpp
  checkpoint.cpp
  replay_state_io.cpp
  network_config.cpp
  memory_plan.cpp
  memory_limit.cpp
  network_side.cpp
  maddpg_learner.cpp
  gae.cpp
  ppo_loss.cpp
  mappo_learner.cpp
  warm_start.cpp
  opponents.cpp
  elo.cpp
  league.cpp
  league_opponent.cpp
  validation.cpp
  rollout.cpp
  training_rounds.cpp
  run_state.cpp
  run_folder.cpp
  trainer.cpp
)

add_library(skyisle_rl STATIC ${RL_CORE_SOURCES} ${RL_TRAINER_SOURCES})
target_compile_options(skyisle_rl PRIVATE ${SKYISLE_WARNINGS})
# Eigen's GEMM kernels are the hot path of the update (README "Performance": >= 3x PyTorch CPU);
# AVX2/FMA roughly doubles them, F16C converts replay observations. PUBLIC, so
# every translation unit that instantiates Eigen templates next to rl/ is compiled
# the same way (no ODR mix of AVX and SSE instantiations or alignments). Not
# -march=native: GCC 12 warns inside Eigen's AVX-512 kernels, and AVX2 is the
# common denominator of x86-64 machines of the last decade.
# Only when the compiler accepts the flags AND the build machine runs such code
# (checked by running a small AVX2/FMA/F16C program at configure time); otherwise
# the portable SSE2 build (Eigen's SSE kernels, scalar float16 conversion), so a
# binary never dies with SIGILL on the machine that built it. OFF forces the
# portable build (tests/CMakeLists.txt builds and tests it as rl_portable_tests).
option(SKYISLE_RL_AVX2 "Compile rl/ with AVX2, FMA and F16C when the build machine supports them" ON)
set(SKYISLE_RL_SIMD_FLAGS -mavx2 -mfma -mf16c)
if(SKYISLE_RL_AVX2)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma -mf16c")
  check_cxx_source_runs([[
    #include <immintrin.h>
    int main() {
      if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma") ||
          !__builtin_cpu_supports("f16c")) return 1;
      volatile float in[8] = {1, 2, 3, 4, 5, 6, 7, 8};
      __m256 a = _mm256_loadu_ps(const_cast<float*>(in));
      __m256 b = _mm256_fmadd_ps(a, a, a);
      __m128i h = _mm256_cvtps_ph(b, 0);
      __m256 c = _mm256_cvtph_ps(h);
      __m256i d = _mm256_add_epi32(_mm256_cvtps_epi32(c), _mm256_set1_epi32(1));
      return _mm256_extract_epi32(d, 0) == 3 ? 0 : 2;   // 1*1+1 = 2, + 1
    }]] SKYISLE_RL_AVX2_RUNS)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT SKYISLE_RL_AVX2_RUNS)
    message(STATUS "rl: AVX2/FMA/F16C not supported by this compiler or CPU; portable build")
  endif()
endif()
if(SKYISLE_RL_AVX2 AND SKYISLE_RL_AVX2_RUNS)
  target_compile_options(skyisle_rl PUBLIC ${SKYISLE_RL_SIMD_FLAGS})
  message(STATUS "rl: compiled with ${SKYISLE_RL_SIMD_FLAGS}")
endif()
# Eigen packs GEMM operands into a temporary block: heap-allocated above
# EIGEN_STACK_ALLOCATION_LIMIT (128 KB), on the stack (alloca) below it. The 10v10
# critic at batch 256 needs ~0.5 MB, so without this every forward/backward would
# malloc (tests/rl/test_mlp.cpp counts). 2 MB fits the 8 MB default thread stack.
target_compile_definitions(skyisle_rl PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=2097152)
target_link_libraries(skyisle_rl PUBLIC skyisle_sim Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# The portable build of the numerical core, always without the SIMD flags, so the
# fallback path is compiled and tested on every machine (rl_portable_tests).
# sim/ is compiled without the flags too, so linking it here mixes nothing.
if(SKYISLE_BUILD_TESTS)
  add_library(skyisle_rl_portable STATIC ${RL_CORE_SOURCES})
  target_compile_options(skyisle_rl_portable PRIVATE ${SKYISLE_WARNINGS})
  target_compile_definitions(skyisle_rl_portable PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=2097152)
  target_link_libraries(skyisle_rl_portable PUBLIC skyisle_sim Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
endif()

# Recipes: named configs (recipes/*.json, docs/training.md "Recipes") embedded at
# build time so `skyisle train --recipe NAME` works from any directory.
file(GLOB SKYISLE_RECIPE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/recipes/*.json)
set(SKYISLE_RECIPES_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_recipes.cpp)
add_custom_command(OUTPUT ${SKYISLE_RECIPES_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/recipes -DOUTPUT=${SKYISLE_RECIPES_CPP}
          -P ${CMAKE_SOURCE_DIR}/recipes/embed_recipes.cmake
  DEPENDS ${SKYISLE_RECIPE_FILES} ${CMAKE_SOURCE_DIR}/recipes/embed_recipes.cmake
  COMMENT "Embedding recipes/*.json")
target_sources(skyisle_rl PRIVATE train_recipe.cpp ${SKYISLE_RECIPES_CPP})
