#!/bin/sh
# bench/peer/run-peer.sh — runs the PyTorch CPU peer of `skyisle bench train`
# (maddpg_update_torch.py) on Debian's OpenBLAS, at its best thread count.
#
# The peer is not part of skyisle, so its packages are installed here, not by
# scripts/install-deps.sh: python3-torch (Debian's torch links libblas.so.3) and
# libopenblas0-pthread (an optimised libblas.so.3). OpenBLAS is selected for this
# process only, through LD_LIBRARY_PATH (the system's libblas.so.3 alternative is
# left as it is), and the BLAS actually loaded is printed from /proc/self/maps
# together with a 1024^3 torch.mm GFLOP/s check. Runs with 1 and 2 threads and
# prints the best as PEER_BEST_UPDATES_PER_S=... (read by `skyisle bench train --peer`).
#
# Usage: bench/peer/run-peer.sh --obs-dims 118,... --act-dims 33,... [--batch 256] [other peer options]
# (the dims are printed by `skyisle bench train`).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3   # Debian's interpreter, where python3-torch lives

need=""
"$py" -c "import torch" >/dev/null 2>&1 || need="$need python3-torch"
dpkg -s libopenblas0-pthread >/dev/null 2>&1 || need="$need libopenblas0-pthread"
if [ -n "$need" ]; then
  echo "run-peer.sh: installing$need (peer only)"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  $sudo apt-get install -y --no-install-recommends $need >/dev/null
fi

arch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)
blasdir=/usr/lib/$arch/openblas-pthread
if [ ! -e "$blasdir/libblas.so.3" ]; then
  echo "run-peer.sh: $blasdir/libblas.so.3 not found (libopenblas0-pthread)" >&2
  exit 1
fi

best=0
best_t=0
for t in 1 2; do
  # OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE may be set on the machine; let OpenBLAS
  # detect the CPU itself, for this command only.
  # A thread count that is pathologically slow (spinning threads on a busy
  # machine) is cut after PEER_TIMEOUT seconds (default 300) and skipped.
  if ! out=$(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE \
        LD_LIBRARY_PATH="$blasdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
        OPENBLAS_NUM_THREADS=$t OMP_NUM_THREADS=$t \
        timeout "${PEER_TIMEOUT:-300}" "$py" "$here/maddpg_update_torch.py" --threads "$t" --check-blas "$@"); then
    echo "$out"
    echo "run-peer.sh: $t threads: no result (failed or longer than ${PEER_TIMEOUT:-300} s)"
    continue
  fi
  echo "$out"
  echo "$out" | grep -q "BLAS loaded: .*openblas" || {
    echo "run-peer.sh: the peer did not load OpenBLAS (see 'BLAS loaded' above)" >&2
    exit 1
  }
  rate=$(echo "$out" | sed -n 's/.*PEER_UPDATES_PER_S=\([0-9.]*\).*/\1/p')
  if awk "BEGIN { exit !($rate > $best) }"; then best=$rate; best_t=$t; fi
done
echo "PEER_BEST_UPDATES_PER_S=$best (threads $best_t)"
