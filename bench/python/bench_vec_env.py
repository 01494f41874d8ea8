#!/usr/bin/python3
"""Python VecEnv throughput beside `skyisle bench sim`, measured in the same run.

For every (envs, threads) pair (default 1/1, 2/2, 8/2) both step the same
scenario (default scenarios/10v10_rectangle.json) with the same envs, threads
and seed, and the very random actions `skyisle bench sim` draws up front (256
frames per env, skyisle._core.bench_sim_actions), after the same 256 warm-up
steps: both fly the same trajectories (the episodes ended are printed to show
it), so the ratio is the cost of the Python path alone. C++ is `skyisle bench sim`
with its defaults otherwise (batch 64: one hand-off per 64 steps); Python calls
``VecEnv.step(actions)`` once per step (the Gymnasium API: 5-tuple, infos built
when an episode ends), ``step_many(64, policy)`` (one call per 64 steps, the
policy a Python callback) and ``send`` / ``recv_ids`` (asynchronous: each env sent
again as soon as it comes back, so nobody waits for the slowest env). Each repeat runs C++ and then the
three Python paths back to back; the rates are medians over the repeats and each ratio is the median of the
repeats' own ratios (Python / the C++ of the same repeat), because a shared machine's speed drifts by tens of
percent between repeats and a ratio taken within one repeat cancels that drift. The spread of the step()
ratios and the load average before and after are printed beside them.

  PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_vec_env.py \\
      --skyisle build/skyisle [--pairs 1/1,2/2,8/2 --steps 5000 --repeat 25]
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
STEP_MANY_BATCH = 64
WARMUP = 256  # `skyisle bench sim`'s warm-up at batch 64: min(500, 4 * batch) steps


def load():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def cpp_rate(args, envs, threads, scenario):
    """(env steps/s, episodes ended incl. warm-up) of one `skyisle bench sim` run."""
    cmd = [args.skyisle, "bench", "sim", "--scenario", scenario, "--envs", str(envs), "--threads",
           str(threads), "--steps", str(args.steps), "--repeat", "1", "--seed", str(args.seed)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    m = re.search(r"env steps/s\s+([0-9.]+)", out)
    e = re.search(r"([0-9]+) episodes ended", out)
    if not m or not e:
        sys.exit(f"bench_vec_env: cannot read 'env steps/s' and 'episodes ended' from:\n{out}")
    return float(m.group(1)), int(e.group(1))


def python_step_rate(env, frames, steps, policy):
    """(env steps/s, episodes ended incl. warm-up) calling step() once per step.
    ``frames`` is a list of (E, U) arrays: picking one is a list lookup, as cheap
    as the C++ bench's pointer into its frames, so the policy's cost is ~0."""
    env.reset()
    episodes = 0
    n, step = len(frames), env.step
    for i in range(WARMUP):
        _, _, _, _, infos = step(frames[i % n])
        if infos:
            episodes += int(np.count_nonzero(infos["_episode"]))
    t0 = time.perf_counter()
    for i in range(WARMUP, WARMUP + steps):
        policy(env.num_envs)
        _, _, _, _, infos = step(frames[i % n])
        if infos:
            episodes += int(np.count_nonzero(infos["_episode"]))
    dt = time.perf_counter() - t0
    return steps * env.num_envs / dt, episodes


def python_step_many_rate(env, frames, steps, cost):
    env.reset()
    i = [0]
    n_frames = len(frames)

    def policy(obs):
        cost(env.num_envs)
        a = frames[i[0] % n_frames]
        i[0] += 1
        return a

    env.step_many(WARMUP, policy)
    t0 = time.perf_counter()
    done = 0
    while done < steps:
        batch = min(STEP_MANY_BATCH, steps - done)
        env.step_many(batch, policy)
        done += batch
    dt = time.perf_counter() - t0
    return steps * env.num_envs / dt


def python_async_rate(env, frames, steps, policy):
    """(env steps/s, episodes ended incl. warm-up) with send / recv: each env is acted
    for (``policy`` of its one row) and sent again the moment recv returns it, so
    Python works on one env while the others step; each env's frame i at its step i,
    the same trajectories as step()."""
    env.reset()
    E, n = env.num_envs, len(frames)
    rows = [[frames[f][k] for f in range(n)] for k in range(E)]  # env k's frame f: a (U,) row
    count = [0] * E
    send, recv_ids, core = env.send, env.recv_ids, env._core
    episodes = 0

    def run(until):
        nonlocal episodes
        for k in range(E):
            send(rows[k][count[k] % n], k)
        left = E
        while left:
            k = int(recv_ids(1, 1)[0])
            episodes += core.recv_ended
            policy(1)
            c = count[k] = count[k] + 1
            if c < until:
                send(rows[k][c % n], k)
            else:
                left -= 1

    run(WARMUP)
    t0 = time.perf_counter()
    run(WARMUP + steps)
    dt = time.perf_counter() - t0
    return steps * E / dt, episodes


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--skyisle", default=os.path.join(SOURCE_DIR, "build", "skyisle"))
    p.add_argument("--scenario", default=os.path.join(SOURCE_DIR, "scenarios", "10v10_rectangle.json"))
    p.add_argument("--pairs", default="1/1,2/2,8/2", help="envs/threads pairs, comma-separated")
    p.add_argument("--steps", type=int, default=5000, help="steps per env per repeat")
    p.add_argument("--repeat", type=int, default=25)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--spin-us", type=int, default=None, help="VecEnv(spin_us=...): idle workers' spin (default 2000)")
    p.add_argument("--policy-us", type=float, default=0.0,
                   help="a policy that costs this many microseconds per num_envs rows it acts for (a busy wait, "
                        "holding the GIL as a numpy or PyTorch forward pass does); 0: free, as bench sim's frames")
    args = p.parse_args()
    try:
        pairs = [tuple(int(x) for x in s.split("/")) for s in args.pairs.split(",")]
        if any(len(q) != 2 or q[0] < 1 or q[1] < 1 for q in pairs):
            raise ValueError
    except ValueError:
        sys.exit(f"bench_vec_env: --pairs: expected envs/threads pairs like 1/1,2/2,8/2, got {args.pairs!r}")

    def policy(rows):
        if args.policy_us > 0:
            until = time.perf_counter() + args.policy_us * 1e-6 * rows / envs
            while time.perf_counter() < until:
                pass

    load0 = load()
    rows = []
    for envs, threads in pairs:
        env = skyisle.VecEnv(args.scenario, num_envs=envs, seed=args.seed, threads=threads, spin_us=args.spin_us)
        frames = list(skyisle._core.bench_sim_actions(env.scenario.json, env.scenario.source, envs, args.seed))
        cpp, py, many, asy, cpp_eps, py_eps, asy_eps = [], [], [], [], 0, 0, 0
        for _ in range(args.repeat):
            r, e = cpp_rate(args, envs, threads, args.scenario)
            cpp.append(r)
            cpp_eps += e
            r, e = python_step_rate(env, frames, args.steps, policy)
            py.append(r)
            py_eps += e
            many.append(python_step_many_rate(env, frames, args.steps, policy))
            r, e = python_async_rate(env, frames, args.steps, policy)
            asy.append(r)
            asy_eps += e
        med = statistics.median

        def ratio(xs):  # each repeat's Python / C++, then the median
            return med(x / c for x, c in zip(xs, cpp))

        rows.append((envs, env.threads, med(cpp), med(py), ratio(py), med(many), ratio(many), med(asy), ratio(asy),
                     min(x / c for x, c in zip(py, cpp)), max(x / c for x, c in zip(py, cpp)),
                     cpp_eps, py_eps, asy_eps))
        env.close()
    load1 = load()

    s = skyisle.load_scenario(args.scenario)
    print(f"scenario  {args.scenario} ({s.team_size(0)} v {s.team_size(1)}), {args.steps} steps per env x "
          f"{args.repeat} repeats (C++ then Python in each), load average {load0:.2f} -> {load1:.2f}")
    print(f"{'envs':>4} {'threads':>7} {'C++ bench sim':>14} {'Python step':>12} {'ratio':>6} {'(min-max)':>11} "
          f"{'step_many':>10} {'ratio':>6} {'send/recv':>10} {'ratio':>6} {'episodes C++/step/async':>24}")
    for envs, threads, c, q, qr, m, mr, a, ar, lo, hi, ce, pe, ae in rows:
        print(f"{envs:>4} {threads:>7} {c:>14.0f} {q:>12.0f} {qr:>6.2f} {f'({lo:.2f}-{hi:.2f})':>11} {m:>10.0f} "
              f"{mr:>6.2f} {a:>10.0f} {ar:>6.2f} {f'{ce}/{pe}/{ae}':>24}")
    print("env steps/s (medians); ratio = median over the repeats of Python / C++ of the same repeat "
          "(target >= 0.90)" +
          (f"; Python's policy costs {args.policy_us:g} us per {envs} envs' rows, C++'s nothing"
           if args.policy_us > 0 else ""))


if __name__ == "__main__":
    main()
