#!/usr/bin/env python3
"""tests/cli/doc_commands_test.py — every command the documentation quotes runs.

The commands are extracted, never copied by hand:
  * README.md, docs/*.md and assets/policies/README.md: every line of a ```sh / ```bash block (continuation
    lines joined, heredocs kept with their command, comments dropped); lines of an
    unlabelled ``` block or an indented (4 spaces) code block that start with
    `skyisle `, `./build/skyisle `, `build/skyisle ` or `scripts/`; and every
    ```python block. An indented `-> TEXT` line right after a command is its quoted
    output.
  * `skyisle COMMAND --help` for every command (discovered from the "Subcommands:"
    lists, as tests/cli/help_cli_test.sh does): every `skyisle ...` (or
    `mpirun ... skyisle ...`) in its "Example:" / "e.g." lines.
  * Inline code spans `skyisle ...` that are whole commands: an argument beyond the
    command's name, no placeholder (SCEN, FILE, KEY=VALUE), no [options] or a|b.

Each command is either skip-listed (SKIP_LIST, with the reason it cannot run in a
test) or runnable (a `skyisle` command, or one of the few other programs
runner() knows how to run safely); a quoted command that is neither fails the
`inventory` part, and so does a skip-list entry that no longer matches anything.
Runnable commands run, in document order, in a scratch copy of the data folders
(DATA_DIRS: scenarios/, experiments/, assets/, docs/, ...), with
`build/skyisle` and `build/python` pointing at the build, after the small-size
substitutions of SUBSTITUTIONS (printed beside each command they change), except
that a command whose output the document quotes runs exactly as quoted and must
print that output. Files an example names without making (battle.skyrep, runs/r1,
obs.csv) come from FIXTURES. Every runnable command must exit 0.

usage: doc_commands_test.py SKYISLE_BIN SOURCE_DIR BUILD_DIR WORK_DIR PART[:K/N]
PART: inventory | readme | docs | help | python; :K/N runs the K-th (from 0) of N
shards of the part's blocks (a fenced block, a --help text), for ctest -j.
"""
from __future__ import annotations

import glob
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field

# Seconds one command may take after substitution; a command slower than this
# needs a substitution (or a skip-list entry), not a longer timeout.
COMMAND_TIMEOUT = 120

# Commands that cannot run in a test: (regex searched in the command, why).
SKIP_LIST = [
    (r"^scripts/run-main\.sh\b", "the quick start on a fresh machine: apt-get as root, then a build; the simulate, "
                                  "replay info and render it runs are the kinds quoted and run here"),
    (r"^scripts/run-tests\.sh\b", "installs packages, builds and runs every ctest, this one included"),
    (r"^scripts/install-deps\.sh\b", "apt-get install as root"),
    (r"^scripts/fuzz\.sh\b", "a second, clang-19 build into build-fuzz/ and 60 s per harness"),
    (r"^scripts/mutants\.sh\b", "rebuilds a copy of the tree once per mutant (minutes each)"),
    (r"^mpirun\b.*--hostfile", "MPI over the machines of a hostfile; with MPI built, the ctest "
                                "experiment_mpi_ablation runs a plan on localhost ranks"),
    (r"^echo .*> */usr/", "writes into the system Python's dist-packages"),
    (r"^skyisle bench train\b.*--peer\b", "the PyTorch peer: bench/peer/run-peer.sh apt-get installs python3-torch "
                                          "and times 1 and 2 threads (minutes)"),
]

# Small sizes for long commands: (subcommands it applies to, option, value, mode,
# why). A subcommand is `simulate`, `bench sim`, ...; mode: "replace" a quoted value,
# "add" the option when it is not quoted, "both".
SUBSTITUTIONS = [
    ({"simulate", "eval", "train"}, "--episodes", "1", "both", "one battle / episode shows the command runs"),
    ({"simulate", "eval", "train"}, "--max-steps", "50", "both", "big scenarios stay, their battles short"),
    ({"bench sim"}, "--steps", "50", "both", "steps per env per repeat"),
    ({"bench sim", "bench train", "bench render", "bench ui"}, "--repeat", "1", "both", "one repeat, no median"),
    ({"bench train"}, "--updates", "2", "both", "updates per repeat"),
    ({"bench train"}, "--buffer", "4096", "both", "replay slots allocated; the default takes up to 2 GiB"),
    ({"bench train"}, "--batch", "32", "both", "a small batch; 50 v 50 at 256 takes seconds per update"),
    ({"bench render"}, "--every", "5", "both", "with --replay: every 5th frame of the replay"),
    ({"bench render", "bench ui", "gui"}, "--frames", "2", "both", "frames per repeat; gui closes after 2"),
    ({"experiment"}, "--budget", "smoke", "both", "the plan's smoke budget; experiment_smoke_* run whole plans"),
    ({"experiment"}, "--groups", "FIRST_GROUP", "add", "only the plan's first group when none is quoted"),
    ({"train"}, "--set bc_episodes", "1", "replace", "behaviour-cloning demonstrations"),
    ({"train"}, "--set bc_epochs", "2", "replace", "behaviour-cloning epochs"),
    ({"train"}, "--set bc_dagger_iters", "1", "replace", "DAgger iterations"),
    ({"train"}, "--set bc_dagger_episodes", "1", "replace", "DAgger missions per iteration"),
]
# Placeholders a quoted command leaves to the reader: (regex, value, why).
PLACEHOLDERS = [
    (r"--seed S\b", "--seed 999", "S: an evaluation seed, the first of the tables'"),
]
# A checkpoint the quoted (long) run writes at episode N, or its validation pick
# (best.safetensors): the shortened run has no episode N and validates nothing, so
# its run folder stands in (eval, simulate, policy take its latest).
EPISODE_CHECKPOINT = re.compile(r"^(.+)/checkpoints/(ckpt_\d+|best)\.safetensors$")
# Python snippets: (regex, replacement, why).
PYTHON_SUBSTITUTIONS = [
    (r"\brange\((\d{3,})\)", "range(50)", "50 steps of a batched loop show it runs"),
]

# Files the --help examples name but do not make: (path, command making it, why).
FIXTURES = [
    ("battle.skyrep", "skyisle simulate scenarios/5v5_rectangle.json --episodes 1 --max-steps 20 --seed 1 "
                      "--record battle.skyrep", "the replay the render/replay/bench examples read"),
    ("runs/r1", "skyisle train scenarios/5v5_rectangle.json --recipe paper-table2 --variant maddpg --episodes 1 "
                "--max-steps 40 --seed 1 --threads 1 --set warmup_steps=16 --set batch_size=8 "
                "--set checkpoint_every=1 --set bc_episodes=0 --out runs/r1", "a training run for policy/gui"),
    ("obs.csv", None, "one zero observation row of runs/r1's red/0 (its size from policy act's own message)"),
    # The from-scratch chain (assets/policies/README.md, docs/training.md "Larger teams"): each stage
    # starts from the previous one's run folder, which another shard's block may have made.
    ("runs/scratch5", "skyisle train scenarios/5v5_rectangle.json --recipe scratch-mappo --episodes 1 --max-steps 20 "
                      "--out runs/scratch5", "the 5v5 run the 7v7 stage starts from"),
    ("runs/scratch7", "skyisle train scenarios/7v7_rectangle.json --recipe scratch-mappo --episodes 1 --max-steps 20 "
                      "--out runs/scratch7", "the 7v7 run the 10v10 stage starts from"),
    ("runs/scratch10", "skyisle train scenarios/10v10_rectangle.json --recipe scratch-mappo --episodes 1 "
                       "--max-steps 20 --out runs/scratch10", "the 10v10 run the 20v20 stage starts from"),
]

# Data folders copied into each scratch folder (commands may write into them, e.g.
# `policy export ... --out assets/policies/...`; the source tree stays untouched).
DATA_DIRS = ["scenarios", "experiments", "assets", "recipes", "tests/data", "tests/ui", "docs"]

SKYISLE_PREFIX = re.compile(r"^(?:\./build/|build/)?skyisle(?=\s|$)")
MD_COMMAND = re.compile(r"^(?:(?:\./build/|build/)?skyisle|scripts/\S+)(?:\s|$)")
SHELL_LANGS = {"sh", "bash", "shell", "console"}
SHELL_OPERATORS = {">", ">>", "<", "|", "||", "&&", ";", "2>&1", "2>", "&>"}


@dataclass
class Command:
    text: str            # as quoted (continuations joined, comment dropped)
    where: str           # FILE:LINE or `skyisle X --help`
    part: str            # readme | docs | help | python
    expect: list = field(default_factory=list)  # quoted output lines (`-> TEXT`)
    python: bool = False
    block: str = ""      # commands of one block run in order in one scratch folder (one shard)


# -- extraction -----------------------------------------------------------------

def strip_comment(line: str) -> str:
    """The line without a trailing `# comment` (a # outside quotes after a blank)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i].rstrip()
    return line.rstrip()


def shell_commands(lines, first_line, where_file):
    """Logical commands of shell lines: (line number, text) with continuations and heredocs."""
    out, i = [], 0
    while i < len(lines):
        line_no, line = first_line + i, strip_comment(lines[i])
        i += 1
        if not line.strip():
            continue
        text = line.strip()
        while text.endswith("\\") and i < len(lines):
            text = text[:-1].rstrip() + " " + strip_comment(lines[i]).strip()
            i += 1
        m = re.search(r"<<-?\s*['\"]?(\w+)['\"]?", text)
        if m:
            body = []
            while i < len(lines) and lines[i].strip() != m.group(1):
                body.append(lines[i])
                i += 1
            i += 1
            text = "\n".join([text] + body + [m.group(1)])
        out.append((f"{where_file}:{line_no}", text))
    return out


INLINE_COMMAND = re.compile(r"`((?:\./build/|build/)?skyisle(?: [^`]+)?)`")
SUBCOMMAND_WORDS = {"bench", "sim", "train", "render", "ui", "policy", "act", "export", "replay", "info", "verify",
                    "export", "validate", "simulate", "eval", "edit", "gui", "experiment"}


def inline_command(span):
    """A `skyisle ...` code span that is a whole command: some argument beyond the
    command's name (`skyisle render` names it), no placeholder (SCEN, FILE, R.skyrep,
    KEY=VALUE), no alternatives or options in brackets, no `...`."""
    tokens = span.split()
    if re.search(r"\.\.\.|[|\[\]]", span):
        return False
    if any(re.search(r"(^|[=/])[A-Z]{2,}|^[A-Z](\.|$)", t) for t in tokens[1:]):
        return False
    return any(t not in SUBCOMMAND_WORDS for t in tokens[1:])


def markdown_commands(path, rel, part):
    lines = open(path, encoding="utf-8").read().split("\n")
    cmds, i, inline_seen = [], 0, set()
    while i < len(lines):
        m = re.match(r"^(\s*)```\s*([\w+-]*)", lines[i])
        if m:
            indent, lang = len(m.group(1)), m.group(2).lower()
            start = i + 1
            i += 1
            while i < len(lines) and not re.match(r"^\s*```", lines[i]):
                i += 1
            body = [l[indent:] if l[:indent].strip() == "" else l for l in lines[start:i]]
            i += 1
            if lang == "python":
                cmds.append(Command("\n".join(body), f"{rel}:{start}", "python", python=True, block=f"{rel}:{start}"))
            elif lang in SHELL_LANGS:
                cmds += [Command(t, w, part, block=f"{rel}:{start}") for w, t in shell_commands(body, start + 1, rel)]
            elif lang == "":
                picked = [(k, l) for k, l in enumerate(body) if MD_COMMAND.match(l.strip())]
                for k, l in picked:
                    for w, t in shell_commands([l], start + 1 + k, rel):
                        cmds.append(Command(t, w, part, block=f"{rel}:{start}"))
            continue
        # An indented code block line that starts a command, its continuations, its `-> output`.
        if re.match(r"^ {4,}\S", lines[i]) and MD_COMMAND.match(lines[i].strip()):
            start = i
            block = [lines[i]]
            while block[-1].rstrip().endswith("\\") and i + 1 < len(lines):
                i += 1
                block.append(lines[i])
            (w, t), = shell_commands(block, start + 1, rel)
            first = start  # the block: the run of indented lines this one is in
            while first > 0 and re.match(r"^ {4,}\S", lines[first - 1]):
                first -= 1
            cmd = Command(t, w, part, block=f"{rel}:{first + 1}")
            while i + 1 < len(lines) and re.match(r"^ {4,}->\s", lines[i + 1]):
                i += 1
                cmd.expect.append(lines[i].strip()[2:].strip())
            cmds.append(cmd)
        else:
            # Inline code spans that are whole commands, once per file.
            for m in INLINE_COMMAND.finditer(lines[i]):
                span = m.group(1).replace("\\|", "|")
                if inline_command(span) and span not in inline_seen:
                    inline_seen.add(span)
                    cmds.append(Command(span, f"{rel}:{i + 1} (inline)", part, block=f"{rel}:{i + 1}"))
        i += 1
    return cmds


def help_text(binary, words):
    r = subprocess.run([binary] + words + ["--help"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise RuntimeError(f"skyisle {' '.join(words)} --help exited {r.returncode}: {r.stderr}")
    return r.stdout


def help_commands(binary):
    """Example commands of every `skyisle ... --help`, deduplicated, in discovery order."""
    found, seen, todo = [], set(), [[]]
    example_cmd = re.compile(r"(?:mpirun\s[^;(),\n]*?\s)?skyisle\s[^;(),\n]*")
    while todo:
        words = todo.pop(0)
        text = help_text(binary, words)
        lines = text.split("\n")
        subs, on = [], False
        for line in lines:
            if line.startswith("Subcommands:"):
                on = True
                continue
            if on and re.match(r"^  [a-z]", line):
                subs.append(line.split()[0])
            elif on and re.match(r"^\S", line):
                on = False
        todo += [words + [s] for s in subs]
        region, in_example = [], False
        for line in lines:
            if "Example:" in line or re.search(r"e\.g\. (mpirun|skyisle)\b", line):
                in_example = True
                region.append(line[line.find("Example:") if "Example:" in line else line.find("e.g."):])
            elif in_example and re.match(r"^\s+(skyisle|mpirun)\s", line):
                region.append(line)
            else:
                in_example = False
        for piece in region:
            for m in example_cmd.finditer(piece):
                t = re.split(r"\s{3,}", m.group(0).strip())[0].strip()
                if t not in seen:
                    seen.add(t)
                    where = f"skyisle {' '.join(words)} --help".replace("  ", " ")
                    found.append(Command(t, where, "help", block=where))
    return found


def all_commands(binary, src):
    cmds = markdown_commands(os.path.join(src, "README.md"), "README.md", "readme")
    # The policies' README, whose commands and figures README.md points to.
    cmds += markdown_commands(os.path.join(src, "assets/policies/README.md"), "assets/policies/README.md", "readme")
    for p in sorted(glob.glob(os.path.join(src, "docs", "*.md"))):
        cmds += markdown_commands(p, os.path.relpath(p, src), "docs")
    return cmds + help_commands(binary)


# -- classification ---------------------------------------------------------------

def normalized(text):
    """The command with `./build/skyisle` / `build/skyisle` written `skyisle` (what SKIP_LIST matches)."""
    return re.sub(r"(^|\s)(?:\./build/|build/)skyisle(?=\s|$)", r"\1skyisle", text)


def skip_reason(cmd):
    if cmd.python:
        return None
    for pattern, why in SKIP_LIST:
        if re.search(pattern, normalized(cmd.text)):
            return why
    return None


def runner(cmd):
    """How to run the command: ('skyisle', tokens) | ('shell', text) | ('python', source) | None."""
    if cmd.python:
        return ("python", cmd.text) if "skyisle" in cmd.text else None
    text = cmd.text
    if SKYISLE_PREFIX.match(text):
        return ("skyisle", shlex.split(SKYISLE_PREFIX.sub("skyisle", text, count=1)))
    # PYTHONPATH=build/python PYTHON -c "...": the module from the build, as quoted.
    if re.match(r"^PYTHONPATH=build/python \S*python3 -c ", text):
        return ("shell", text)
    # ninja -C build TARGET: a dry run (-n) — the target exists; the test never builds.
    m = re.match(r"^ninja -C build (\S+)$", text)
    if m:
        return ("shell", f"ninja -n -C \"$SKYISLE_BUILD_DIR\" {m.group(1)}")
    # cmake --install build --component C: into a scratch DESTDIR, never the system.
    m = re.match(r"^cmake --install build (--component \S+)$", text)
    if m:
        return ("shell", f"DESTDIR=\"$PWD/destdir\" cmake --install \"$SKYISLE_BUILD_DIR\" {m.group(1)}")
    # cat > FILE <<'X' ... X: writes a file into the scratch folder.
    if re.match(r"^cat > [\w./-]+ <<", text) and not re.search(r"> */", text):
        return ("shell", text)
    return None


def subcommand(tokens):
    words = tokens[1:3]
    if words and words[0] in ("bench", "replay", "policy") and len(words) > 1:
        return " ".join(words)
    return words[0] if words else ""


def first_group(plan_path):
    try:
        with open(plan_path, encoding="utf-8") as f:
            return json.load(f)["runs"][0]["group"]
    except (OSError, ValueError, KeyError, IndexError) as e:
        raise RuntimeError(f"{plan_path}: cannot read the plan's first group: {e}") from None


def substitute(tokens, quoted_output, cwd):
    """Tokens after SUBSTITUTIONS, and the reasons of those applied. A command whose
    output the document quotes (`-> TEXT`) runs as quoted, so the quoted figures are
    checked (the docs quote scripted battles only: seconds each)."""
    tokens = list(tokens)
    if quoted_output:
        return tokens, []
    sub = subcommand(tokens)
    applied = []
    for k, t in enumerate(tokens):
        m = EPISODE_CHECKPOINT.match(t)
        if m and not os.path.exists(os.path.join(cwd, t)):
            tokens[k] = m.group(1)
            applied.append(f"{m.group(1)} for {t} (the short run's latest checkpoint)")
    for subs, option, value, mode, why in SUBSTITUTIONS:
        if sub not in subs or (mode == "add" and option in tokens):
            continue
        if value == "FIRST_GROUP":
            value = first_group(os.path.join(cwd, tokens[2]))
        if option.startswith("--set "):
            key = option.split()[1]
            for k in range(len(tokens) - 1):
                if tokens[k] == "--set" and tokens[k + 1].startswith(key + "=") and tokens[k + 1] != f"{key}={value}":
                    tokens[k + 1] = f"{key}={value}"
                    applied.append(f"{key}={value} ({why})")
            continue
        if option in tokens:
            k = tokens.index(option)
            if k + 1 < len(tokens) and tokens[k + 1] != value:
                tokens[k + 1] = value
                applied.append(f"{option} {value} ({why})")
        elif mode in ("add", "both"):
            tokens += [option, value]
            applied.append(f"{option} {value} ({why})")
    return tokens, applied


def join_shell(tokens):
    return " ".join(t if t in SHELL_OPERATORS else shlex.quote(t) for t in tokens)


# -- running -----------------------------------------------------------------------

class Scratch:
    def __init__(self, binary, src, build, work):
        self.binary, self.src, self.build, self.dir = binary, src, build, work
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(os.path.join(work, "build"))
        for d in DATA_DIRS:
            shutil.copytree(os.path.join(src, d), os.path.join(work, d))
        os.symlink(binary, os.path.join(work, "build", "skyisle"))
        os.symlink(os.path.join(build, "python"), os.path.join(work, "build", "python"))
        self.env = dict(os.environ, PATH=os.path.join(work, "build") + os.pathsep + os.environ.get("PATH", ""),
                        SKYISLE_BUILD_DIR=build, PYTHONDONTWRITEBYTECODE="1")

    def run(self, shell_text, timeout=COMMAND_TIMEOUT, env=None):
        t0 = time.monotonic()
        try:
            r = subprocess.run(["bash", "-c", shell_text], cwd=self.dir, env=env or self.env, capture_output=True,
                               text=True, timeout=timeout)
            rc, out, err = r.returncode, r.stdout, r.stderr
        except subprocess.TimeoutExpired as e:
            rc, out, err = "timeout", (e.stdout or b"").decode(errors="replace"), \
                (e.stderr or b"").decode(errors="replace")
        return rc, out, err, time.monotonic() - t0

    def fixtures_for(self, text):
        """Makes the FIXTURES the command names that do not exist yet."""
        for path, make, _ in FIXTURES:
            if re.search(r"--out\s+" + re.escape(path) + r"(?![\w.-])", text):
                continue  # the command makes it
            if re.search(r"(?<![\w/.-])" + re.escape(path) + r"(?![\w.-])", text) and \
                    not os.path.exists(os.path.join(self.dir, path)):
                if path == "obs.csv":
                    self.fixtures_for("runs/r1")
                    with open(os.path.join(self.dir, "probe.csv"), "w") as f:
                        f.write("0\n")
                    _, _, err, _ = self.run("skyisle policy act runs/r1 --agent red/0 --obs probe.csv")
                    m = re.search(r"observes (\d+)", err)
                    if not m:
                        raise RuntimeError(f"fixture obs.csv: no observation size in: {err}")
                    with open(os.path.join(self.dir, path), "w") as f:
                        f.write(",".join(["0"] * int(m.group(1))) + "\n")
                    continue
                rc, out, err, _ = self.run(make)
                if rc != 0:
                    raise RuntimeError(f"fixture {path}: `{make}` exited {rc}: {err[-800:]}")


def module_python():
    """The interpreter the Python module is built for: /usr/bin/python3 when present, as
    python/CMakeLists.txt chooses (a python3 first on PATH may lack numpy), else this one."""
    return "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def shard_of(cmds, part, shard, shards):
    """The commands of `part` whose block falls to `shard` (0-based) of `shards`:
    blocks dealt round-robin in document order, a block never split."""
    blocks = []
    for c in cmds:
        if c.part == part and c.block not in blocks:
            blocks.append(c.block)
    mine = set(blocks[shard::shards])
    return [c for c in cmds if c.part == part and c.block in mine]


def run_part(cmds, scratch, part):
    failures, ran, skipped = [], 0, 0
    for c in cmds:
        if skip_reason(c):
            skipped += 1
            continue
        how = runner(c)
        if how is None:
            continue  # the inventory part reports it
        kind, what = how
        applied, env = [], None
        if kind == "skyisle":
            text = c.text
            for pattern, value, why in PLACEHOLDERS:
                text, n = re.subn(pattern, value, text)
                if n:
                    applied.append(f"{value} ({why})")
            tokens, more = substitute(runner(Command(text, c.where, c.part))[1], bool(c.expect), scratch.dir)
            applied += more
            shell_text = join_shell(tokens)
            if subcommand(tokens) == "gui" and not os.environ.get("DISPLAY"):
                shell_text = "xvfb-run -a -s '-screen 0 1600x900x24' " + shell_text
        elif kind == "python":
            source = what
            for pattern, repl, why in PYTHON_SUBSTITUTIONS:
                source, n = re.subn(pattern, repl, source)
                if n:
                    applied.append(f"{repl} ({why})")
            name = "snippet_" + re.sub(r"\W", "_", c.where) + ".py"
            with open(os.path.join(scratch.dir, name), "w", encoding="utf-8") as f:
                f.write(source)
            shell_text = f"{shlex.quote(module_python())} {name}"
            env = dict(scratch.env, PYTHONPATH=os.path.join(scratch.dir, "build", "python"))
        else:
            shell_text = what
        try:
            scratch.fixtures_for(shell_text)
        except RuntimeError as e:
            failures.append(f"{c.where}: {e}")
            print(f"FAIL {c.where}: {e}")
            continue
        rc, out, err, secs = scratch.run(shell_text, env=env)
        ran += 1
        shown = c.text if not c.python else f"(python block, {c.text.count(chr(10)) + 1} lines)"
        print(f"{'ok  ' if rc == 0 else 'FAIL'} {c.where} ({secs:.1f} s): {shown}")
        if applied:
            print("       as: " + shell_text.replace("\n", "\n           "))
            print("       with " + "; ".join(applied))
        if rc != 0:
            tail = (err.strip() or out.strip())[-1500:]
            failures.append(f"{c.where}: `{shown}` exited {rc}")
            print("       " + tail.replace("\n", "\n       "))
            continue
        if c.expect:
            for want in c.expect:
                if want not in out:
                    failures.append(f"{c.where}: output lacks the quoted '{want}'")
                    print(f"FAIL {c.where}: the document quotes '-> {want}'; the output was:\n{out[-800:]}")
    print(f"{part}: {ran} commands ran, {skipped} skip-listed, {len(failures)} failed")
    return failures


def inventory(cmds):
    failures = []
    used = set()
    counts = {}
    for c in cmds:
        counts[c.part] = counts.get(c.part, 0) + 1
        for k, (pattern, _) in enumerate(SKIP_LIST):
            if not c.python and re.search(pattern, normalized(c.text)):
                used.add(k)
        why = skip_reason(c)
        how = runner(c)
        if why:
            print(f"skip {c.where}: {c.text.splitlines()[0]}  -- {why}")
        elif how is None:
            failures.append(f"{c.where}: `{c.text}` is neither runnable (runner()) nor in SKIP_LIST")
            print(f"FAIL {c.where}: `{c.text}` is neither runnable nor skip-listed: teach runner() to run it "
                  f"safely in a scratch folder, or add it to SKIP_LIST with the reason")
        else:
            print(f"run  {c.where}: {c.text.splitlines()[0] if not c.python else '(python block)'}")
    for k, (pattern, why) in enumerate(SKIP_LIST):
        if k not in used:
            failures.append(f"SKIP_LIST entry /{pattern}/ matches no quoted command (stale)")
            print(f"FAIL SKIP_LIST entry /{pattern}/ ({why}) matches no quoted command: remove it")
    # The extractors themselves: each source must yield commands (a broken parser finds none).
    for part, least in (("readme", 8), ("docs", 10), ("help", 20), ("python", 1)):
        if counts.get(part, 0) < least:
            failures.append(f"only {counts.get(part, 0)} {part} commands found (expected >= {least})")
            print(f"FAIL only {counts.get(part, 0)} {part} commands found (expected >= {least}): extraction broken?")
    print(f"inventory: {len(cmds)} quoted commands ({counts}), {len(failures)} problems")
    return failures


def main(argv):
    if len(argv) != 6:
        print(__doc__.split("usage:")[1].strip())
        return 2
    binary, src, build, work = (os.path.abspath(a) for a in argv[1:5])
    part, shard, shards = argv[5], 0, 1
    m = re.fullmatch(r"(\w+):(\d+)/(\d+)", part)
    if m:
        part, shard, shards = m.group(1), int(m.group(2)), int(m.group(3))
    cmds = all_commands(binary, src)
    if part == "inventory":
        failures = inventory(cmds)
    elif part in ("readme", "docs", "help", "python"):
        if part == "python" and not glob.glob(os.path.join(build, "python", "skyisle", "_core*")):
            print("python module not built (build/python/skyisle/_core*): nothing to run")
            return 77
        failures = run_part(shard_of(cmds, part, shard, shards), Scratch(binary, src, build, work), part)
    else:
        print(f"unknown PART {part!r} (inventory, readme, docs, help, python)")
        return 2
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
