#!/usr/bin/env python3
"""Quality figures for docs/results.md: train every built-in task with both presets and three
seeds through the real CLI, evaluate with `eqln eval --json`, and print a Markdown table.

    cargo build --release && python3 scripts/quality.py [--tasks toy,phi1] [--seeds 0,1,2] [--out DIR]

Full schedules (Table 2): about 20 minutes on two cores.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tasks", default="toy,phi1,phi2,phi3,phi4")
    ap.add_argument("--presets", default="paper,default")
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--out", default="target/quality")
    ap.add_argument("--eqln", default=os.path.join(ROOT, "target", "release", "eqln"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    print("| task | preset | seed | starts | training MSE | extrapolation MSE | non-zero params | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for preset in args.presets.split(","):
        for task in args.tasks.split(","):
            for seed in args.seeds.split(","):
                model = os.path.join(args.out, f"{task}-{preset}-{seed}.json")
                start = time.time()
                subprocess.run(
                    [args.eqln, "train", "--task", task, "--preset", preset, "--seed", seed,
                     "-o", model, "-q"],
                    check=True, stdout=subprocess.DEVNULL)
                wall = time.time() - start
                ev = json.loads(subprocess.run(
                    [args.eqln, "eval", model, "--task", task, "--json"],
                    check=True, capture_output=True, text=True).stdout)
                starts = json.load(open(model))["training"]["config"]["restarts"]
                print(f"| {task} | {preset} | {seed} | {starts} | {ev['training_mse']:.2e} | "
                      f"{ev['extrapolation_mse']:.2e} | {ev['nonzero_parameters']} | {wall:.0f} |",
                      flush=True)


if __name__ == "__main__":
    sys.exit(main())
