"""Writing a run of another program as a rac run directory (what `rac-train plot` reads:
crates/rac-train/src/report/runs.rs): numbers as Rust prints them, rac's mean/std, finished.json,
and a directory that refuses to be overwritten unless it holds a run of the same program.
Shared by the reference scripts (benches/sb3_learning.py, benches/ref_sac_discrete.py)."""

import decimal
import json
import math
import os
import sys

# rac's evaluation (crates/rac-train/src/train/session/mod.rs, eval.rs).
EVAL_SEED_OFFSET = 1_000_000
EVAL_MAX_STEPS = 27_000


def rust_float(x):
    """`format!("{x}")` of an f64: shortest round-trip digits, never an exponent, no `.0`."""
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    text = format(decimal.Decimal(repr(x)), "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text


def toml_float(x):
    """A float as the toml crate writes it, which is how a sweep names a run (`l0.1`, `l1.0`)."""
    text = rust_float(x)
    if math.isfinite(x) and float(x).is_integer():
        text += ".0"
    return text


def mean_std(xs):
    """crates/rac-train/src/stats.rs's mean_std, in its order of operations (left-to-right sums,
    population std), so that the same returns give the same bits."""
    n = float(len(xs))
    total = 0.0
    for x in xs:
        total += x
    mean = total / n
    squares = 0.0
    for x in xs:
        squares += (x - mean) * (x - mean)
    return mean, math.sqrt(squares / n)


def write_finished(run_dir, step, reason):
    """crates/rac-train/src/train/logs/finished.rs: serde_json's compact form and a newline."""
    with open(os.path.join(run_dir, "finished.json"), "w") as f:
        f.write(json.dumps({"step": step, "reason": reason}, separators=(",", ":")) + "\n")


def prepare_run_dir(run_dir, overwrite, reg, files, tool):
    """Makes `run_dir`; an existing run there is refused (exit 2) unless `overwrite` and it is a
    run of `reg`, whose `files` are then removed first. `tool` names the script in messages."""
    config = os.path.join(run_dir, "config.json")
    if os.path.exists(config):
        try:
            found = json.load(open(config)).get("reg")
        except (OSError, ValueError):
            found = None
        if not overwrite:
            print(
                f"{tool}: {config} exists (a run is there); refusing to overwrite it. "
                f"Pass --overwrite to replace a {reg} run, or another --out/--seed.",
                file=sys.stderr,
            )
            sys.exit(2)
        if found != reg:
            print(
                f"{tool}: {config} is not a {reg} run (reg = {found!r}); "
                f"--overwrite replaces only {reg} runs.",
                file=sys.stderr,
            )
            sys.exit(2)
        for name in files:
            path = os.path.join(run_dir, name)
            if os.path.exists(path):
                os.remove(path)
    os.makedirs(run_dir, exist_ok=True)
