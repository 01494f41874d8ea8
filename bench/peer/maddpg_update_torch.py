#!/usr/bin/env python3
"""bench/peer/maddpg_update_torch.py — the PyTorch CPU peer of `skyisle bench train`
(README: Performance). Run it through bench/peer/run-peer.sh, which selects
Debian's OpenBLAS and the best thread count. Same networks and the same
update as rl/maddpg.cpp: per agent an actor obs->64->64->act and a centralized
critic (all obs + all actions)->64->64->1, ReLU, Adam (critic 1e-3, actor 1e-4),
grad-norm clip 0.5, target networks with soft update tau 0.01; critic loss
IS-weighted MSE against r + disc * Q'(o', mu'(o')); actor loss -Q with the
agent's discrete heads as straight-through Gumbel-softmax plus the 1e-3 logit
regulariser. One "update" = every agent's critic and actor step on one batch.
Usage: python3 maddpg_update_torch.py --obs-dims 118,... --act-dims 33,... [--batch 256]
(the dims are printed by `skyisle bench train`). Prints updates/s (median) and
PEER_UPDATES_PER_S=... ; --check-blas first prints the BLAS library this process
mapped (/proc/self/maps) and the GFLOP/s of a 1024^3 torch.mm.
"""
import argparse, statistics, time
import torch
import torch.nn as nn
import torch.nn.functional as F


def mlp(i, o, h=64):
    return nn.Sequential(nn.Linear(i, h), nn.ReLU(), nn.Linear(h, h), nn.ReLU(), nn.Linear(h, o))


def heads_of(act_dim):
    # continuous 2, then radar 11, then (fighters) jammer 12 and attack N+1
    if act_dim == 13:
        return [11]
    return [11, 12, act_dim - 2 - 23]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--obs-dims", required=True)
    ap.add_argument("--act-dims", required=True)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--updates", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--temperature", type=float, default=1.0)
    ap.add_argument("--check-blas", action="store_true")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    if a.check_blas:
        x, y = torch.rand(1024, 1024), torch.rand(1024, 1024)
        torch.mm(x, y)  # loads the BLAS
        with open("/proc/self/maps") as f:
            libs = sorted({l.split()[-1] for l in f if "blas" in l.lower() and ".so" in l})
        t0 = time.perf_counter()
        for _ in range(5):
            torch.mm(x, y)
        g = 5 * 2 * 1024 ** 3 / (time.perf_counter() - t0) / 1e9
        print(f"BLAS loaded: {', '.join(libs) or 'none found'}; torch.mm 1024^3: {g:.1f} GFLOP/s "
              f"({a.threads} threads)")
    obs = [int(x) for x in a.obs_dims.split(",")]
    act = [int(x) for x in a.act_dims.split(",")]
    N, B = len(obs), a.batch
    D = sum(obs) + sum(act)
    actors = [mlp(o, u) for o, u in zip(obs, act)]
    critics = [mlp(D, 1) for _ in range(N)]
    t_actors = [mlp(o, u) for o, u in zip(obs, act)]
    t_critics = [mlp(D, 1) for _ in range(N)]
    for t, s in zip(t_actors + t_critics, actors + critics):
        t.load_state_dict(s.state_dict())
    a_opt = [torch.optim.Adam(m.parameters(), lr=1e-4) for m in actors]
    c_opt = [torch.optim.Adam(m.parameters(), lr=1e-3) for m in critics]
    o = [torch.rand(B, d) * 2 - 1 for d in obs]
    on = [torch.rand(B, d) * 2 - 1 for d in obs]
    ac = [torch.rand(B, d) for d in act]
    r = torch.randn(B, N)
    disc = torch.full((B, 1), 0.857)
    w = torch.rand(B, 1)

    def act_of(raw, dim, hard_only):
        out = [torch.tanh(raw[:, :2])]
        off = 2
        for k in heads_of(dim):
            l = raw[:, off:off + k]
            if hard_only:
                y = F.one_hot(l.argmax(1), k).float()
            else:
                y = F.gumbel_softmax(l, tau=a.temperature, hard=True)
            out.append(y)
            off += k
        return torch.cat(out, 1)

    def one_update():
        with torch.no_grad():
            na = [act_of(t_actors[j](on[j]), act[j], True) for j in range(N)]
            nin = torch.cat(on + na, 1)
        cin = torch.cat(o + ac, 1)
        for i in range(N):
            with torch.no_grad():
                y = r[:, i:i + 1] + disc * t_critics[i](nin)
            q = critics[i](cin)
            loss = (w * (q - y) ** 2).mean()
            c_opt[i].zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(critics[i].parameters(), 0.5)
            c_opt[i].step()
            raw = actors[i](o[i])
            acts = list(ac)
            acts[i] = act_of(raw, act[i], False)
            pl = -critics[i](torch.cat(o + acts, 1)).mean() + 1e-3 * (raw ** 2).mean()
            a_opt[i].zero_grad()
            pl.backward()
            nn.utils.clip_grad_norm_(actors[i].parameters(), 0.5)
            a_opt[i].step()
            with torch.no_grad():
                for t, s in ((t_actors[i], actors[i]), (t_critics[i], critics[i])):
                    for tp, sp in zip(t.parameters(), s.parameters()):
                        tp.mul_(0.99).add_(sp, alpha=0.01)

    one_update()
    rates = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        for _ in range(a.updates):
            one_update()
        rates.append(a.updates / (time.perf_counter() - t0))
    print(f"torch {torch.__version__} CPU, {N} agents, critic input {D}, batch {B}, {a.threads} threads: "
          f"{statistics.median(rates):.2f} updates/s (median of {a.repeats})")
    print(f"PEER_UPDATES_PER_S={statistics.median(rates):.3f}")


if __name__ == "__main__":
    main()
