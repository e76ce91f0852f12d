"""The tables of docs/results.md and README.md that quote committed summaries, generated from
them, so that no quoted number drifts from the summary.json it comes from.

    python3 scripts/results_doc.py docs/results.md README.md          (rewrite the blocks)
    python3 scripts/results_doc.py --check docs/results.md README.md  (exit 1 where one differs)

A block is the text between a marker line and `<!-- end -->`:

    <!-- groups: results/STUDY/summary.json [env=E] [lambda=L] [reg=R,S] -->
        per group: n, the final return and the AUC as mean ± sample std [95% t-interval]
    <!-- comparisons: results/STUDY/summary.json [env=E] [lambda=L] [reg=R,S] [metric=final|auc] -->
        per comparison with the baseline: difference [95% Welch CI], Welch p, Holm-adjusted p
        over the summary's family (its m in the header), the detectable difference, the verdict
    <!-- verdicts: results/STUDY/summary.json [filters] -->
        one line per regularizer and lambda: the four verdicts (final, AUC; greedy and training,
        the training ones from the summary-train.json beside it) with the differences

    <!-- claims: results/STUDY/summary-claims.md id=ID -->
        one claim's section of summary-claims.md (`rac-train plot --claims paper`) as it is:
        the paper's sentence, how it is answered, the numbers, the tests, the verdict
    <!-- claim-verdicts: results/STUDY/summary-claims.json -->
        one line per claim: the paper's sentence and the verdict

    <!-- calibration: results/calibration-1m/summary.json -->
        per env and seed rac's final and best greedy evaluation at 1M steps beside Tianshou's
        published SAC (the max over training, mean ± std over 10 seeds), and how many of
        Tianshou's standard deviations rac's best lies from its mean; before the study lands,
        a line saying that it has not run

    <!-- sparsity: results/tabular-sparsity/summary.json -->
        per regularizer the smallest lambda with full support over the random MDPs (geometric
        mean, log10 mean ± std [95% CI], range, how often last), and on seed 0's Gridworld

Filters keep the rows whose field equals the value (a comma-separated list allows several).
Numbers are formatted as `rac-train plot` formats them (1 decimal from 10 up, 2 from 1, 3 below).
crates/rac-train/tests/docs_numbers.rs runs the check.
"""

import json
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MARK = re.compile(r"^<!-- (groups|comparisons|verdicts|sparsity|claims|claim-verdicts|calibration): (\S+)((?: \w+=\S+)*) -->$")
END = "<!-- end -->"


def digits(x):
    a = abs(x)
    return 1 if a >= 10 else 2 if a >= 1 else 3


def num(x, d):
    return "-" if x is None or not math.isfinite(x) else f"{x:.{d}f}"


def interval(ci, d):
    lo, hi = ci
    if lo is None or hi is None:
        return ""
    return f" [{lo:.{d}f}, {hi:.{d}f}]"


def p_value(p):
    if p is None:
        return "-"
    return f"{p:.3f}" if p >= 0.001 else f"{p:.1e}"


def estimate(e):
    d = digits(e["mean"])
    return f"{num(e['mean'], d)} ± {num(e['std'], d)}{interval(e['ci'], d)}"


def keep(row, filters):
    for key, values in filters.items():
        if str(row.get(key)) not in values.split(","):
            return False
    return True


def load(path):
    full = ROOT / path
    try:
        return json.loads(full.read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"results_doc.py: cannot read {path}: {e}")


def groups_table(s, filters):
    rows = ["| env | lambda | regularizer | n | final: mean ± std [95% CI] | AUC: mean ± std [95% CI] |",
            "|---|---|---|---|---|---|"]
    for g in s["groups"]:
        if keep(g, filters):
            rows.append(f"| {g['env']} | {g['lambda']} | {g['reg']} | {g['n']} | "
                        f"{estimate(g['final'])} | {estimate(g['auc'])} |")
    return rows


def contrast_cells(c):
    d = digits(c["difference"])
    diff = f"{c['difference']:+.{d}f}{interval(c['ci'], d)}"
    det = "-" if c["detectable"] is None else f"±{num(c['detectable'], d)}"
    return f"{diff} | {p_value(c['welch_p'])} | {p_value(c['adjusted_p'])} | {det} | {c['verdict']}"


def comparisons_table(s, filters):
    metric = filters.pop("metric", "final,auc").split(",")
    m = s["family"]["size"]
    rows = [f"| env | lambda | regularizer | against | metric | difference [95% CI] | Welch p | "
            f"adjusted p (Holm, m = {m}) | detectable | verdict |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for c in s["comparisons"]:
        if not keep(c, filters):
            continue
        for key in metric:
            rows.append(f"| {c['env']} | {c['lambda']} | {c['reg']} | {c['baseline']} | "
                        f"{'AUC' if key == 'auc' else key} | {contrast_cells(c[key])} |")
    return rows


def short(c):
    d = digits(c["difference"])
    v = c["verdict"]
    v = "**better**" if v == "better" else "**worse**" if v == "worse" else "no detectable difference"
    return f"{v} ({c['difference']:+.{d}f}{interval(c['ci'], d)})"


def verdicts_table(s, path, filters):
    train_path = path.replace("summary.json", "summary-train.json")
    t = load(train_path) if (ROOT / train_path).is_file() else None
    train = {(c["env"], c["lambda"], c["reg"]): c for c in (t or {}).get("comparisons", [])}
    rows = ["| env | lambda | regularizer (n vs n) | greedy, final | greedy, AUC | training, final | training, AUC |",
            "|---|---|---|---|---|---|---|"]
    for c in s["comparisons"]:
        if not keep(c, filters):
            continue
        tc = train.get((c["env"], c["lambda"], c["reg"]))
        tcells = f"{short(tc['final'])} | {short(tc['auc'])}" if tc else "- | -"
        rows.append(f"| {c['env']} | {c['lambda']} | {c['reg']} vs {c['baseline']} "
                    f"({c['n']} vs {c['n_baseline']}) | {short(c['final'])} | {short(c['auc'])} | {tcells} |")
    return rows


def sig(x):
    return f"{x:.3g}"


def sparsity_table(s, path):
    grid = load(path.replace("summary.json", "seed0/summary.json"))["gridworld"]
    rows = [f"| regularizer | random MDPs (n) | geometric mean | log10: mean ± std [95% CI] | range | "
            f"last to full support | Gridworld (seed 0) |",
            "|---|---|---|---|---|---|---|"]
    order = sorted(s["groups"].items(), key=lambda kv: -kv[1]["geometric_mean"])
    for reg, g in order:
        lo, hi = g["log10_ci95"]
        gw = grid.get(reg, {}).get("smallest_lambda_with_full_support")
        rows.append(f"| {reg} | {g['n']} | {sig(g['geometric_mean'])} | {g['log10_mean']:.3f} ± "
                    f"{g['log10_std']:.3f} [{lo:.3f}, {hi:.3f}] | {sig(g['min'])} - {sig(g['max'])} | "
                    f"{int(g['times_last_to_full_support'])} of {g['n']} | {sig(gw) if gw else '-'} |")
    return rows


def claim_section(path, filters):
    full = ROOT / path
    try:
        text = full.read_text()
    except OSError as e:
        sys.exit(f"results_doc.py: cannot read {path}: {e}")
    head = f"### {filters['id']}"
    lines = text.split("\n")
    if head not in lines:
        sys.exit(f"results_doc.py: {path} has no section `{head}`")
    i = lines.index(head)
    j = i + 1
    while j < len(lines) and not lines[j].startswith("### "):
        j += 1
    while lines[j - 1] == "":
        j -= 1
    # One level down: the doc's section holds the claims.
    return ["#" + lines[i]] + lines[i + 1:j]


def claim_verdicts(s):
    rows = ["| the paper says | verdict | tests run (of the full grid's) |", "|---|---|---|"]
    for c in s["claims"]:
        ran = sum(1 for t in c["tests"] if t["p"] is not None)
        if c["needed"] is None:
            verdict, of = f"view: {c['verdict']}", f"{ran}"
        else:
            verdict, of = c["verdict"].split(" (")[0], f"{ran} of {c['needed']}"
        rows.append(f"| {c['paper']} | {verdict} | {of} |")
    return rows


# Tianshou's MuJoCo benchmark, SAC (examples/mujoco/README.md at commit e605bde): the max over
# 1M steps of the average test return, mean and std over 10 seeds, on the -v3 tasks.
TIANSHOU_SAC = {"Hopper": (3542.2, 51.5), "HalfCheetah": (12138.8, 1049.3)}


def run_evals(study, group, seed):
    """The eval.csv rows (after the header) of `group`'s run of `seed` in `study`, found by its
    directory name `REG-lLAMBDA-sSEED` (LAMBDA as the sweep wrote it: 1.0 for the label 1)."""
    for run in sorted((study / group["env"]).glob(f"{group['reg']}-l*-s{seed}")):
        if float(run.name[len(group["reg"]) + 2:].rsplit("-s", 1)[0]) == float(group["lambda"]):
            return (run / "eval.csv").read_text().strip().split("\n")[1:]
    sys.exit(f"results_doc.py: no run of {group['env']} {group['reg']} lambda {group['lambda']} seed {seed} in {study}")


def calibration_table(path):
    full = ROOT / path
    if not full.exists():
        return [f"**Not run yet** (`{path}` is not there): `scripts/paper_grid.sh` runs it after the grid."]
    s = load(path)
    rows = ["| env | seed | final eval return | best eval return over training | Tianshou SAC (best, 10 seeds) | rac's best, in Tianshou's stds from its mean |",
            "|---|---|---|---|---|---|"]
    for g in s["groups"]:
        ref = TIANSHOU_SAC.get(g["env"])
        for seed, final in zip(g["seeds"], g["final"]["values"]):
            best = max(float(line.split(",")[1]) for line in run_evals(full.parent, g, seed))
            where = "-" if ref is None else f"{(best - ref[0]) / ref[1]:+.1f}"
            published = "-" if ref is None else f"{ref[0]:.1f} ± {ref[1]:.1f}"
            rows.append(f"| {g['env']} | {seed} | {num(final, digits(final))} | {num(best, digits(best))} | {published} | {where} |")
    return rows


def block(kind, path, args):
    filters = dict(a.split("=", 1) for a in args.split())
    if kind == "claims":
        return claim_section(path, filters)
    if kind == "calibration":
        return calibration_table(path)
    s = load(path)
    if kind == "sparsity":
        return sparsity_table(s, path)
    if kind == "claim-verdicts":
        return claim_verdicts(s)
    if kind == "groups":
        return groups_table(s, filters)
    if kind == "comparisons":
        return comparisons_table(s, filters)
    return verdicts_table(s, path, filters)


def render(text, name):
    out, lines, i = [], text.split("\n"), 0
    while i < len(lines):
        line = lines[i]
        out.append(line)
        m = MARK.match(line)
        i += 1
        if not m:
            continue
        j = i
        while j < len(lines) and lines[j] != END:
            j += 1
        if j == len(lines):
            sys.exit(f"results_doc.py: {name}: `{line}` has no `{END}`")
        out.extend(block(m.group(1), m.group(2), m.group(3)))
        out.append(END)
        i = j + 1
    return "\n".join(out)


def main():
    args = sys.argv[1:]
    check = bool(args) and args[0] == "--check"
    files = args[1:] if check else args
    if not files:
        sys.exit("usage: python3 scripts/results_doc.py [--check] FILE.md [...]")
    stale = []
    for name in files:
        path = ROOT / name
        text = path.read_text()
        new = render(text, name)
        if new != text:
            if check:
                stale.append(name)
            else:
                path.write_text(new)
                print(f"{name}: tables rewritten")
    if stale:
        print(f"results_doc.py: the tables of {', '.join(stale)} differ from the committed summaries: "
              f"run `python3 scripts/results_doc.py {' '.join(files)}` and commit", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
