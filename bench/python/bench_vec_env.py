#!/usr/bin/python3
"""Python VecEnv throughput beside `skyisle bench sim`, measured in the same run.

Both step the same scenario (default scenarios/10v10_rectangle.json) with the same
number of envs and threads and random actions for every UAV, drawn up front (256
frames) so the timing is the environment's, not the generator's. Repeats
alternate C++ and Python; medians are reported with their ratio.

  PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_vec_env.py \
      --skyisle build/skyisle [--envs 1 --threads 0 --steps 5000 --repeat 5]

Defaults are those of `skyisle bench sim` (1 env; --threads 0 = min(envs, 2)).
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np

import skyisle

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))


def cpp_rate(args, scenario):
    cmd = [args.skyisle, "bench", "sim", "--scenario", scenario, "--envs", str(args.envs), "--threads",
           str(args.threads), "--steps", str(args.steps), "--repeat", "1", "--seed", str(args.seed)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    m = re.search(r"env steps/s\s+([0-9.]+)", out)
    if not m:
        sys.exit(f"bench_vec_env: cannot read 'env steps/s' from:\n{out}")
    return float(m.group(1))


def python_rate(env, frames, steps):
    env.reset()
    warm = min(steps, 500)
    for i in range(warm):
        env.step(frames[i % len(frames)])
    episodes = 0
    t0 = time.perf_counter()
    for i in range(steps):
        env.step(frames[i % len(frames)])
        episodes += int(np.count_nonzero(env.terminated | env.truncated))
    dt = time.perf_counter() - t0
    return steps * env.num_envs / dt, episodes


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--skyisle", default=os.path.join(SOURCE_DIR, "build", "skyisle"))
    p.add_argument("--scenario", default=os.path.join(SOURCE_DIR, "scenarios", "10v10_rectangle.json"))
    p.add_argument("--envs", type=int, default=1)
    p.add_argument("--threads", type=int, default=0, help="0: min(envs, 2), as skyisle bench sim")
    p.add_argument("--steps", type=int, default=5000, help="steps per env per repeat")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    if args.threads == 0:
        args.threads = min(args.envs, 2)

    env = skyisle.VecEnv(args.scenario, num_envs=args.envs, seed=args.seed, threads=args.threads)
    rng = np.random.default_rng(args.seed)
    frames = [env.random_actions(rng, np.zeros_like(env.actions)) for _ in range(256)]
    cpp, py, eps = [], [], 0
    for _ in range(args.repeat):
        cpp.append(cpp_rate(args, args.scenario))
        r, e = python_rate(env, frames, args.steps)
        py.append(r)
        eps += e
    c, q = statistics.median(cpp), statistics.median(py)
    s = env.scenario
    print(f"scenario           {args.scenario} ({s.team_size(0)} v {s.team_size(1)})")
    print(f"envs / threads     {args.envs} / {env.threads}, {args.steps} steps per env x {args.repeat} repeats "
          f"(alternating), {eps} Python episodes ended")
    print(f"C++ skyisle bench sim  env steps/s {c:.0f} (median; min {min(cpp):.0f}, max {max(cpp):.0f})")
    print(f"Python skyisle.VecEnv  env steps/s {q:.0f} (median; min {min(py):.0f}, max {max(py):.0f})")
    print(f"ratio Python / C++ {q / c:.2f} (target >= 0.50)")


if __name__ == "__main__":
    main()
