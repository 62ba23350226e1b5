#!/usr/bin/env python3
"""Instruction profile of one paper-scenario run (BENCHMARKS.md, "Profile").

Runs `target/release/examples/profile_paper` under callgrind with 1 and with 3
runs of the paper scenario, in-process and through the FMUs, and subtracts:
the difference is the cost of 2 runs without loading and instantiation.
Instruction counts do not depend on the machine's load, so this section is
reproducible on a busy machine where the timings are not.

    python3 bench/profile.py [--exe target/release/examples/profile_paper] [--json OUT]

Prints a Markdown section; with --json also writes the figures.
"""

import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

STEPS = 15_000
FMI_FUNCTIONS = ("fmi2SetReal", "fmi2GetReal", "fmi2DoStep")


def callgrind(exe, mode, runs, out_dir):
    out = os.path.join(out_dir, f"cg.{mode}.{runs}")
    subprocess.run(
        ["valgrind", "--tool=callgrind", "--dump-instr=no", "--compress-pos=no", "--compress-strings=no",
         f"--callgrind-out-file={out}", exe, mode, str(runs)],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return parse(out)


def parse(path):
    """Self cost by (object, function), and calls + inclusive cost of calls into FMI functions."""
    self_cost = collections.Counter()
    calls = collections.Counter()
    inclusive = collections.Counter()
    obj = fn = cfn = None
    pending_call = None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("ob="):
                obj = os.path.basename(line[3:])
            elif line.startswith("fn="):
                fn = line[3:]
            elif line.startswith("cfn="):
                cfn = line[4:]
            elif line.startswith("calls="):
                pending_call = int(line[6:].split()[0])
            elif line and (line[0].isdigit() or line[0] in "+-*"):
                parts = line.split()
                if len(parts) < 2:
                    continue
                cost = int(parts[1])
                if pending_call is not None:
                    if cfn in FMI_FUNCTIONS and obj.startswith("profile_paper"):
                        calls[cfn] += pending_call
                        inclusive[cfn] += cost
                    pending_call = None
                else:
                    self_cost[(obj, fn)] += cost
    return self_cost, calls, inclusive


def per_run(one, three):
    """(three − one) / 2: the cost of one run without the one-off setup."""
    s1, c1, i1 = one
    s3, c3, i3 = three
    keys = set(s1) | set(s3)
    self_cost = {k: (s3.get(k, 0) - s1.get(k, 0)) / 2 for k in keys}
    calls = {k: (c3.get(k, 0) - c1.get(k, 0)) / 2 for k in FMI_FUNCTIONS}
    incl = {k: (i3.get(k, 0) - i1.get(k, 0)) / 2 for k in FMI_FUNCTIONS}
    return self_cost, calls, incl


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="target/release/examples/profile_paper")
    ap.add_argument("--json")
    ap.add_argument("--top", type=int, default=12)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        inproc = per_run(callgrind(args.exe, "inprocess", 1, d), callgrind(args.exe, "inprocess", 3, d))
        fmi = per_run(callgrind(args.exe, "fmi", 1, d), callgrind(args.exe, "fmi", 3, d))
    total_in = sum(inproc[0].values())
    total_fmi = sum(fmi[0].values())
    print("## Profile: instructions of one paper-scenario run (callgrind)\n")
    print("Written by `python3 bench/profile.py` (valgrind's callgrind on "
          "`target/release/examples/profile_paper`, 3 runs minus 1 run, so loading and instantiating are "
          "left out). Instruction counts are the same on a busy and on a quiet machine.\n")
    print("| run | instructions per run | per step | ratio |")
    print("|---|---|---|---|")
    print(f"| in-process (`models` crate) | {total_in:,.0f} | {total_in / STEPS:,.0f} | |")
    print(f"| through the 3 FMUs (Rust master) | {total_fmi:,.0f} | {total_fmi / STEPS:,.0f} | "
          f"{total_fmi / total_in:.2f}× |")
    print()
    _, calls, incl = fmi
    print("| FMI function (all 3 FMUs) | calls per step | instructions per call, inside the FMU |")
    print("|---|---|---|")
    for k in FMI_FUNCTIONS:
        if calls[k]:
            print(f"| `{k}` | {calls[k] / STEPS:.0f} | {incl[k] / calls[k]:,.0f} |")
    print()
    print(f"Where the instructions of the FMI run go (self cost per step, top {args.top}):\n")
    print("| per step | object | function |")
    print("|---|---|---|")
    for (obj, fn), c in sorted(fmi[0].items(), key=lambda kv: -kv[1])[: args.top]:
        print(f"| {c / STEPS:,.0f} | {obj} | `{fn[:90]}` |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"inprocess_instructions_per_run": total_in, "fmi_instructions_per_run": total_fmi,
                       "calls_per_step": {k: calls[k] / STEPS for k in FMI_FUNCTIONS},
                       "instructions_per_call": {k: (incl[k] / calls[k] if calls[k] else None)
                                                 for k in FMI_FUNCTIONS}}, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
