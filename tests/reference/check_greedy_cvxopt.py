#!/usr/bin/env python3
"""Self-check for greedy_cvxopt.py (closed forms + KKT residuals).

Run:  .venv/bin/python tests/reference/check_greedy_cvxopt.py
Runs the script end-to-end through its JSON stdin/stdout interface, and also
imports it to measure the raw (unpolished) cvxopt error.
"""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import greedy_cvxopt as G  # noqa: E402


def softmax(z):
    z = z - z.max()
    e = np.exp(z)
    return e / e.sum()


def sparsemax(z):
    zs = np.sort(z)[::-1]
    cs = np.cumsum(zs)
    k = np.arange(1, len(z) + 1)
    supp = 1 + k * zs > cs
    kmax = k[supp][-1]
    tau = (cs[kmax - 1] - 1) / kmax
    return np.maximum(z - tau, 0.0)


SHANNON = {"family": "shannon"}
SPARSE = {"family": "tsallis", "k": 0.5, "q": 2}
KKT_FAMILIES = {
    "cos(pi/2)": {"family": "cos", "theta": math.pi / 2},
    "exp(k=0,q=e)": {"family": "exp", "k": 0, "q": math.e},
    "exp(k=1,q=2)": {"family": "exp", "k": 1, "q": 2},
    "min(shannon,tsallis(2,2))": {"family": "min", "a": SHANNON,
                                  "b": {"family": "tsallis", "k": 2, "q": 2}},
    "sum(shannon+tsallis(.5,2))": {"family": "sum", "terms": [[1, SHANNON], [1, SPARSE]]},
    "tsallis(k=2,q=3)": {"family": "tsallis", "k": 2, "q": 3},
    "tsallis(k=1,q=1.5)": {"family": "tsallis", "k": 1, "q": 1.5},
    "tsallis(k=1,q=0.5)": {"family": "tsallis", "k": 1, "q": 0.5},
    "sin(theta=1)": {"family": "sin", "theta": 1.0},
}


def random_cases(rng, phi):
    out = []
    for n in (2, 3, 5, 10, 50):
        for scale in (0.1, 1, 10):
            for lam in (0.01, 0.1, 1, 10, 100):
                q = rng.uniform(-1, 2, n) * scale
                out.append({"phi": phi, "q": q.tolist(), "lambda": lam})
    return out


def run_script(cases):
    t0 = time.time()
    r = subprocess.run([sys.executable, os.path.join(HERE, "greedy_cvxopt.py")],
                       input=json.dumps({"cases": cases}), capture_output=True,
                       text=True, check=True)
    return json.loads(r.stdout), time.time() - t0


def raw_policy(case):
    q = np.asarray(case["q"], float)
    c = (q - q.max()) / case["lambda"]
    pieces = [G.Piece(t) for t in G.normalise(case["phi"])]
    with np.errstate(all="ignore"):
        return G.cvx_solve(c, pieces)[0]


def main():
    rng = np.random.default_rng(12345)
    worst_all = 0.0
    total_cases, total_time = 0, 0.0
    for name, phi, truth in [
        ("shannon vs softmax", SHANNON, lambda q, l: softmax(q / l)),
        ("tsallis(.5,2) vs sparsemax", SPARSE, lambda q, l: sparsemax(q / l)),
    ]:
        cases = random_cases(rng, phi)
        out, dt = run_script(cases)
        total_cases += len(cases); total_time += dt
        errs, raw_errs = [], []
        for case, p in zip(cases, out["policies"]):
            t = truth(np.asarray(case["q"]), case["lambda"])
            errs.append(np.max(np.abs(np.asarray(p) - t)))
            raw_errs.append(np.max(np.abs(raw_policy(case) - t)))
        i = int(np.argmax(errs))
        worst_all = max(worst_all, errs[i])
        print(f"{name:30s} cases={len(cases)} max|err|={max(errs):.2e} "
              f"(raw cvxopt {max(raw_errs):.2e}, #raw>1e-9: {sum(e > 1e-9 for e in raw_errs)}) "
              f"kkt={out['max_kkt_residual']:.2e} time/case={dt / len(cases) * 1e3:.1f}ms")
        if errs[i] > 1e-9:
            print("   worst:", cases[i]["lambda"], len(cases[i]["q"]), out["diagnostics"][i])
    worst_kkt = 0.0
    for name, phi in KKT_FAMILIES.items():
        cases = random_cases(rng, phi)
        out, dt = run_script(cases)
        total_cases += len(cases); total_time += dt
        kk = [d["kkt"] for d in out["diagnostics"]]
        npol = sum(d.get("polished", False) for d in out["diagnostics"])
        moves = [d.get("polish_move", 0.0) for d in out["diagnostics"]]
        sums = max(abs(sum(p) - 1) for p in out["policies"])
        mn = min(min(p) for p in out["policies"])
        worst_kkt = max(worst_kkt, max(kk))
        print(f"{name:30s} cases={len(cases)} max kkt={max(kk):.2e} polished={npol} "
              f"max polish move={max(moves):.2e} |sum-1|={sums:.1e} min pi={mn:.1e} "
              f"time/case={dt / len(cases) * 1e3:.1f}ms")
        i = int(np.argmax(kk))
        if kk[i] > 1e-9:
            print("   worst:", cases[i]["lambda"], len(cases[i]["q"]), out["diagnostics"][i])
    print(f"total {total_cases} cases, {total_time:.1f}s "
          f"({total_time / total_cases * 1e3:.1f} ms/case incl. process start)")
    ok = worst_all <= 1e-9 and worst_kkt <= 1e-9
    print("OK" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
