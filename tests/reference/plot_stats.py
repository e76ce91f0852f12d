"""Reference numbers for `rac-train plot`'s summary.json (crates/rac-train/tests/plot_stats.py).

Reads the per-seed values that summary.json holds and recomputes, with NumPy and SciPy, every
statistic rac computed from them; prints one JSON object:

    {"groups": [{"env", "reg", "lambda", "final": M, "auc": M}],
     "comparisons": [{"env", "lambda", "reg", "baseline", "final": C, "auc": C}]}

    M = {"mean", "std" (np.std ddof=1), "iqm" (scipy.stats.trim_mean(x, 0.25)),
         "ci" (np.percentile bootstrap of the mean), "ci_sd" (the Monte Carlo scale, see below)}
    C = {"difference", "welch_t", "welch_df", "welch_p" (scipy.stats.ttest_ind(x, y,
         equal_var=False)), "p_improvement" (scipy.stats.mannwhitneyu(x, y).statistic / (n m)),
         "ci", "p_improvement_ci" (percentile bootstraps, each group resampled on its own),
         "ci_sd"}

The bootstraps draw RESAMPLES resamples (NumPy's default_rng(0)), far more than rac's 10,000,
so that their own Monte Carlo error is small next to rac's. "ci_sd" is the standard error of
the bootstrapped statistic (the sd of the resampled means or differences): rac's interval ends
should lie within a small multiple of it. Usage: python plot_stats.py SUMMARY_JSON
"""

import json
import sys

import numpy as np
from scipy import stats

RESAMPLES = 200_000


def mean_ci(x, rng):
    x = np.asarray(x, dtype=float)
    idx = rng.integers(0, len(x), size=(RESAMPLES, len(x)))
    means = x[idx].mean(axis=1)
    return np.percentile(means, [2.5, 97.5]).tolist(), float(means.std())


def estimate(values, rng):
    x = np.asarray(values, dtype=float)
    out = {"mean": float(x.mean()), "iqm": float(stats.trim_mean(x, 0.25))}
    if len(x) >= 2:
        out["std"] = float(x.std(ddof=1))
        out["ci"], out["ci_sd"] = mean_ci(x, rng)
    return out


def p_improvement(x, y):
    return float(stats.mannwhitneyu(x, y, alternative="greater").statistic / (len(x) * len(y)))


def contrast(xs, ys, rng):
    x, y = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    out = {"difference": float(x.mean() - y.mean()), "p_improvement": p_improvement(x, y)}
    if len(x) >= 2 and len(y) >= 2:
        t = stats.ttest_ind(x, y, equal_var=False)
        out.update(welch_t=float(t.statistic), welch_df=float(t.df), welch_p=float(t.pvalue))
        ix = rng.integers(0, len(x), size=(RESAMPLES, len(x)))
        iy = rng.integers(0, len(y), size=(RESAMPLES, len(y)))
        rx, ry = x[ix], y[iy]
        diffs = rx.mean(axis=1) - ry.mean(axis=1)
        out["ci"] = np.percentile(diffs, [2.5, 97.5]).tolist()
        out["ci_sd"] = float(diffs.std())
        # P(X > Y) of each pair of resamples: wins + ties / 2 over n m.
        gt = (rx[:, :, None] > ry[:, None, :]).mean(axis=(1, 2))
        eq = (rx[:, :, None] == ry[:, None, :]).mean(axis=(1, 2))
        out["p_improvement_ci"] = np.percentile(gt + 0.5 * eq, [2.5, 97.5]).tolist()
    return out


def main():
    summary = json.load(open(sys.argv[1]))
    rng = np.random.default_rng(0)
    groups = {(g["env"], g["reg"], g["lambda"]): g for g in summary["groups"]}
    out = {"groups": [], "comparisons": []}
    for g in summary["groups"]:
        out["groups"].append({
            "env": g["env"], "reg": g["reg"], "lambda": g["lambda"],
            "final": estimate(g["final"]["values"], rng),
            "auc": estimate(g["auc"]["values"], rng),
        })
    for c in summary["comparisons"]:
        x = groups[(c["env"], c["reg"], c["lambda"])]
        y = groups[(c["env"], c["baseline"], c["lambda"])]
        out["comparisons"].append({
            "env": c["env"], "lambda": c["lambda"], "reg": c["reg"], "baseline": c["baseline"],
            "final": contrast(x["final"]["values"], y["final"]["values"], rng),
            "auc": contrast(x["auc"]["values"], y["auc"]["values"], rng),
        })
    print(json.dumps(out))


if __name__ == "__main__":
    main()
