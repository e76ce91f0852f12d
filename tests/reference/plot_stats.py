"""Reference numbers for `rac-train plot`'s summary.json (crates/rac-train/tests/plot_stats.py).

Reads the per-seed values that summary.json holds and recomputes, with NumPy and SciPy, every
statistic rac computed from them; prints one JSON object:

    {"groups": [{"env", "reg", "lambda", "final": M, "auc": M}],
     "comparisons": [{"env", "lambda", "reg", "baseline", "final": C, "auc": C}]}

    M = {"mean", "std" (np.std ddof=1), "iqm" (scipy.stats.trim_mean(x, 0.25)),
         "ci" (scipy.stats.t.interval of the mean)}
    C = {"difference", "welch_t", "welch_df", "welch_p" (scipy.stats.ttest_ind(x, y,
         equal_var=False)), "ci" (its confidence_interval(0.95)), "p_improvement"
         (scipy.stats.mannwhitneyu(x, y).statistic / (n m)), "p_improvement_ci" (a percentile
         bootstrap, each group resampled on its own), "adjusted_p" (Holm over every welch_p of
         the summary, written out here), "detectable" ((t.ppf(1 - 0.05 / (2 m)) + t.ppf(0.8))
         * the standard error, at Welch's df), "verdict"}

The bootstrap draws RESAMPLES resamples (NumPy's default_rng(0)), far more than rac's 10,000,
so that its own Monte Carlo error is small next to rac's. Usage: python plot_stats.py
SUMMARY_JSON
"""

import json
import sys

import numpy as np
from scipy import stats

RESAMPLES = 200_000


def estimate(values):
    x = np.asarray(values, dtype=float)
    out = {"mean": float(x.mean()), "iqm": float(stats.trim_mean(x, 0.25))}
    if len(x) >= 2:
        out["std"] = float(x.std(ddof=1))
        lo, hi = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
        out["ci"] = [float(lo), float(hi)]
    return out


def holm(ps):
    """Holm's step-down adjusted p-values (None stays None and is not counted)."""
    idx = sorted((i for i, p in enumerate(ps) if p is not None), key=lambda i: ps[i])
    m, running, out = len(idx), 0.0, [None] * len(ps)
    for j, i in enumerate(idx):
        running = max(running, min(1.0, (m - j) * ps[i]))
        out[i] = running
    return out, m


def p_improvement(x, y):
    return float(stats.mannwhitneyu(x, y, alternative="greater").statistic / (len(x) * len(y)))


def contrast(xs, ys, rng):
    x, y = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    out = {"difference": float(x.mean() - y.mean()), "p_improvement": p_improvement(x, y)}
    if len(x) >= 2 and len(y) >= 2:
        t = stats.ttest_ind(x, y, equal_var=False)
        out.update(welch_t=float(t.statistic), welch_df=float(t.df), welch_p=float(t.pvalue))
        ci = t.confidence_interval(0.95)
        out["ci"] = [float(ci.low), float(ci.high)]
        out["se"] = float(np.sqrt(x.var(ddof=1) / len(x) + y.var(ddof=1) / len(y)))
        ix = rng.integers(0, len(x), size=(RESAMPLES, len(x)))
        iy = rng.integers(0, len(y), size=(RESAMPLES, len(y)))
        rx, ry = x[ix], y[iy]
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
            "final": estimate(g["final"]["values"]),
            "auc": estimate(g["auc"]["values"]),
        })
    for c in summary["comparisons"]:
        x = groups[(c["env"], c["reg"], c["lambda"])]
        y = groups[(c["env"], c["baseline"], c["lambda"])]
        out["comparisons"].append({
            "env": c["env"], "lambda": c["lambda"], "reg": c["reg"], "baseline": c["baseline"],
            "final": contrast(x["final"]["values"], y["final"]["values"], rng),
            "auc": contrast(x["auc"]["values"], y["auc"]["values"], rng),
        })
    contrasts = [c[m] for c in out["comparisons"] for m in ("final", "auc")]
    adjusted, m = holm([c.get("welch_p") for c in contrasts])
    for c, adj in zip(contrasts, adjusted):
        c["adjusted_p"] = adj
        if adj is not None:
            level = 0.05 / m
            c["detectable"] = float((stats.t.ppf(1 - level / 2, c["welch_df"])
                                     + stats.t.ppf(0.8, c["welch_df"])) * c["se"])
        called = adj is not None and adj < 0.05
        c["verdict"] = ("better" if c["difference"] > 0 else "worse") if called else "no detectable difference"
    out["family_size"] = m
    print(json.dumps(out))


if __name__ == "__main__":
    main()
