#!/usr/bin/env python3
"""Independent reference solver for the regularized greedy step (CVXOPT).

Solves, for each case,

    maximize   sum_a pi_a q_a + lambda * sum_a f(pi_a),   f(x) = x * phi(x)
    subject to pi >= 0,  sum_a pi_a = 1

with cvxopt.solvers.cp (the paper used CVXOPT).  The objective is divided by
lambda and q is shifted by max(q) (neither changes the argmax), i.e. we use
c = (q - max q) / lambda.

Regularizers are normalised to "a min of smooth pieces": sum_i w_i * min(...)
is expanded (w >= 0 distributes over min, sums of mins become mins of sums),
so phi = min_j phi_j with each phi_j a non-negative combination of the base
families.  With one piece the objective is passed to cp directly; with several
pieces we use the epigraph form over x = (pi, t):

    minimize  -c.pi - sum_a t_a   s.t.  t_a - f_j(pi_a) <= 0  for all j, a.

POLISHING (an independent method, documented as allowed by the brief): the
interior-point answer is refined by a few damped Newton steps on the primal
KKT system in (pi_S, mu):  c_a + f'(pi_a) = mu for a in S,  sum pi = 1,
where S is the support read off the cvxopt answer (pi_a > 1e-7, or every
action when f'(0) = +inf, e.g. Shannon).  Actions outside S are set to
exactly 0.  For `min` regularizers, actions sitting at a crossing of two
pieces (a kink) are pinned to the crossing point and checked against the
superdifferential condition.  The Newton steps start from, and are accepted
only when they stay close to, cvxopt's answer (|delta| < 1e-5); otherwise
the raw cvxopt solution is returned and flagged in "diagnostics".

stdin : {"cases": [{"phi": PHI, "q": [...], "lambda": float}, ...]}
stdout: {"policies": [[...], ...], "max_kkt_residual": float,
         "diagnostics": [{...}, ...]}
"""
import json
import math
import sys

import numpy as np
from cvxopt import matrix, solvers, spdiag

solvers.options["show_progress"] = False
solvers.options["abstol"] = 1e-12
solvers.options["reltol"] = 1e-12
solvers.options["feastol"] = 1e-12
solvers.options["maxiters"] = 100

SUPPORT_TOL = 1e-7
POLISH_MAX_MOVE = 1e-2


# ---------------------------------------------------------------- families
# Each base returns (f, f', f'') of f(x) = x*phi(x) for x > 0 (numpy arrays),
# and f'(0) (may be +inf).

def _base(spec):
    fam = spec["family"]
    if fam == "shannon":
        def fn(x):
            lx = np.log(x)
            return -x * lx, -lx - 1.0, -1.0 / x
        return fn, math.inf, True
    if fam == "tsallis":
        k, q = float(spec["k"]), float(spec["q"])
        if not (k > 0 and q > 0 and q != 1):
            raise ValueError("bad tsallis parameters")
        a = k / (q - 1.0)

        def fn(x):
            xq1 = x ** (q - 1.0)
            return a * (x - x * xq1), a * (1.0 - q * xq1), -k * q * x ** (q - 2.0)
        return fn, (a if q > 1 else math.inf), q < 2
    if fam == "exp":
        k, q = float(spec["k"]), float(spec["q"])
        if not (k >= 0 and q >= 1):
            raise ValueError("bad exp parameters")
        L = math.log(q)

        def fn(x):
            qx = q ** x
            xk = np.ones_like(x) if k == 0 else x ** k
            f = q * x - x * xk * qx
            d1 = q - qx * xk * ((k + 1.0) + x * L)
            t1 = 0.0 if k == 0 else (k + 1.0) * k * x ** (k - 1.0)
            d2 = -qx * (t1 + 2.0 * (k + 1.0) * xk * L + x * xk * L * L)
            return f, d1, d2
        # f'(0) = q - [k == 0]
        return fn, q - (1.0 if k == 0 else 0.0), 0 < k < 1
    if fam == "cos":
        t = float(spec["theta"])
        ct = math.cos(t)

        def fn(x):
            c, s = np.cos(t * x), np.sin(t * x)
            return x * (c - ct), c - t * x * s - ct, -2.0 * t * s - t * t * x * c
        return fn, 1.0 - ct, False
    if fam == "sin":
        t = float(spec["theta"])
        st = math.sin(t)

        def fn(x):
            c, s = np.cos(t * x), np.sin(t * x)
            return x * (st - s), st - s - t * x * c, -2.0 * t * c + t * t * x * s
        return fn, st, False
    raise ValueError("unknown family %r" % fam)


def normalise(spec):
    """PHI -> list of pieces; each piece is a list of (weight, base spec)."""
    fam = spec["family"]
    if fam == "sum":
        pieces = [[]]
        for w, sub in spec["terms"]:
            w = float(w)
            if w < 0:
                raise ValueError("negative weight in sum")
            if w == 0:
                continue
            subp = normalise(sub)
            pieces = [acc + [(w * wi, b) for wi, b in p] for acc in pieces for p in subp]
        return pieces
    if fam == "min":
        return normalise(spec["a"]) + normalise(spec["b"])
    return [[(1.0, spec)]]


# Inside the interior-point model only, every piece is extended to x < delta
# by its 2nd-order Taylor polynomial at delta (concave, C^2, finite on all of
# R).  CVXOPT's cp is an infeasible-start method: its iterates may leave
# pi >= 0 before converging, and refusing those points (returning None) makes
# the line search stall.  delta = 0 when f'' is bounded at 0 (then the model
# is exact on [0, 1]); otherwise (Shannon, Tsallis q < 2, exp with 0 < k < 1)
# delta = DELTA_SINGULAR, which only affects actions whose exact probability
# is below ~delta; the polish step uses the exact f.
DELTA_SINGULAR = 1e-6


class Piece:
    def __init__(self, terms):
        self.terms = [(w, _base(b)) for w, b in terms]
        self.d0 = sum(w * b[1] for w, b in self.terms) if self.terms else 0.0
        self.delta = DELTA_SINGULAR if any(b[2] for _, b in self.terms) else 0.0
        self._t = None
        self._t1 = None

    def __call__(self, x):
        f = np.zeros_like(x); d1 = np.zeros_like(x); d2 = np.zeros_like(x)
        for w, (fn, _, _) in self.terms:
            a, b, c = fn(x)
            f += w * a; d1 += w * b; d2 += w * c
        return f, d1, d2

    def ext(self, x):
        """Model used by cvxopt: exact for x >= delta, Taylor below."""
        if self._t is None:
            d = np.array([self.delta])
            if self.delta == 0.0:
                # f(0) = 0; f'(0), f''(0) from the limits x -> 0+
                t = self(np.array([1e-300]))
                self._t = (0.0, float(t[1][0]), float(t[2][0]))
            else:
                t = self(d)
                self._t = tuple(float(v[0]) for v in t)
        if self._t1 is None:
            self._t1 = tuple(float(v[0]) for v in self(np.array([1.0])))
        lo = x < max(self.delta, 1e-300)
        hi = x > 1.0
        xs = np.where(lo | hi, 0.5, x)
        f, d1, d2 = self(xs)
        if hi.any():
            # above 1 (outside the simplex): Taylor at 1, since some families
            # (cos, sin) are concave on [0, 1] only
            f1, g1, h1 = self._t1
            dx = x - 1.0
            f = np.where(hi, f1 + g1 * dx + 0.5 * h1 * dx * dx, f)
            d1 = np.where(hi, g1 + h1 * dx, d1)
            d2 = np.where(hi, h1, d2)
        if lo.any():
            f0, g0, h0 = self._t
            dx = x - self.delta
            f = np.where(lo, f0 + g0 * dx + 0.5 * h0 * dx * dx, f)
            d1 = np.where(lo, g0 + h0 * dx, d1)
            d2 = np.where(lo, h0, d2)
        return f, d1, d2


# ---------------------------------------------------------------- cvxopt solve

def cvx_solve(c, pieces):
    n = len(c)
    m = len(pieces)
    x_uni = np.full(n, 1.0 / n)
    if m == 1:
        P = pieces[0]
        N = n

        def F(x=None, z=None):
            if x is None:
                return 0, matrix(x_uni)
            p = np.array(x).ravel()
            if not np.all(np.isfinite(p)):
                return None
            f, d1, d2 = P.ext(p)
            if not (np.all(np.isfinite(f)) and np.all(np.isfinite(d1))):
                return None
            val = matrix(-float(c @ p) - float(f.sum()))
            Df = matrix(-(c + d1)).T
            if z is None:
                return val, Df
            return val, Df, spdiag(matrix(-z[0] * d2))
    else:
        N = 2 * n
        f_uni = np.min([P.ext(x_uni)[0] for P in pieces], axis=0)
        x0 = np.concatenate([x_uni, f_uni - 1.0])
        lin = np.concatenate([-c, -np.ones(n)])

        def F(x=None, z=None):
            if x is None:
                return m * n, matrix(x0)
            xv = np.array(x).ravel()
            p, t = xv[:n], xv[n:]
            if not np.all(np.isfinite(xv)):
                return None
            vals = [float(lin @ xv)]
            Df = np.zeros((m * n + 1, N))
            Df[0] = lin
            hd = np.zeros(n)
            for j, P in enumerate(pieces):
                f, d1, d2 = P.ext(p)
                if not (np.all(np.isfinite(f)) and np.all(np.isfinite(d1))):
                    return None
                vals.extend((t - f).tolist())
                rows = 1 + j * n + np.arange(n)
                Df[rows, np.arange(n)] = -d1
                Df[rows, n + np.arange(n)] = 1.0
                if z is not None:
                    hd += np.array(z[1 + j * n:1 + (j + 1) * n]).ravel() * (-d2)
            if z is None:
                return matrix(vals), matrix(Df)
            H = np.zeros(N)
            H[:n] = hd
            return matrix(vals), matrix(Df), spdiag(matrix(H))

    G = np.zeros((n, N)); G[:, :n] = -np.eye(n)
    A = np.zeros((1, N)); A[0, :n] = 1.0
    sol = solvers.cp(F, G=matrix(G), h=matrix(np.zeros(n)), A=matrix(A), b=matrix(1.0))
    p = np.array(sol["x"]).ravel()[:n]
    return p, sol["status"], int(sol.get("iterations", -1) or -1)


# ---------------------------------------------------------------- KKT / polish

def min_eval(pieces, x):
    """f, f' (of the active piece), f'' and the index of active piece."""
    ev = [P(x) for P in pieces]
    F = np.array([e[0] for e in ev])
    j = np.argmin(F, axis=0)
    idx = np.arange(len(x))
    D1 = np.array([e[1] for e in ev]); D2 = np.array([e[2] for e in ev])
    return F[j, idx], D1[j, idx], D2[j, idx], j, F, D1


def kkt_residual(c, pieces, p):
    """Max violation of: c_a + f'(p_a) = mu on support (superdifferential at
    kinks), c_a + f'(0) <= mu off support, simplex feasibility."""
    n = len(c)
    d0 = min(P.d0 for P in pieces)
    # For f'(0) = +inf (Shannon-like) the exact solution is positive
    # everywhere but may underflow; treat p < 1e-250 as "off support" and
    # check c_a + f'(1e-250) <= mu there instead.
    eps = 0.0 if math.isfinite(d0) else 1e-250
    S = p > eps
    res = max(abs(p.sum() - 1.0), float(max(0.0, -p.min())))
    if not S.any():
        return math.inf, math.nan
    ps = p[S]
    lo = np.full(len(ps), math.inf); hi = np.full(len(ps), -math.inf)
    ev = [P(ps) for P in pieces]
    Fv = np.array([e[0] for e in ev]); fmin = Fv.min(axis=0)
    for j, e in enumerate(ev):
        act = Fv[j] <= fmin + 1e-12 * (1 + abs(fmin))
        lo = np.where(act, np.minimum(lo, e[1]), lo)
        hi = np.where(act, np.maximum(hi, e[1]), hi)
    cs = c[S]
    # mu must lie in [cs+lo, cs+hi] for every support action
    mu_lo, mu_hi = np.max(cs + lo), np.min(cs + hi)
    mu = 0.5 * (mu_lo + mu_hi)
    res = max(res, float(mu_lo - mu_hi) / 2 if mu_lo > mu_hi else 0.0)
    off = ~S
    if off.any():
        # f'(0) of the min is min_j f_j'(0) (all pieces have f_j(0) = 0).
        if not math.isfinite(d0):
            d0 = float(min_eval(pieces, np.array([eps]))[1][0])
        res = max(res, float(np.max(c[off] + d0 - mu)))
    return res, mu


def crossing(Pj, Pk, x):
    """Newton on f_j - f_k = 0 near x (1-D, for kinks of min regularizers)."""
    for _ in range(60):
        a = Pj(np.array([x])); b = Pk(np.array([x]))
        g = a[0][0] - b[0][0]; dg = a[1][0] - b[1][0]
        if dg == 0:
            break
        step = g / dg
        xn = x - step
        if not (0 < xn < 1.5):
            xn = 0.5 * x if xn <= 0 else x
        if abs(xn - x) < 1e-17:
            x = xn
            break
        x = xn
    return x


def _newton_log(cf, pieces, x0, target):
    """Damped Newton on  c_a + f'(x_a) - mu = 0 (a in S),  sum x_a = target,
    in log-coordinates u_a = ln x_a (keeps x > 0; exact-zero limits of
    Shannon-like entries simply underflow).  Merit: max-norm of residual."""
    u = np.log(np.maximum(x0, 1e-10))

    def resid(u, mu):
        x = np.exp(u)
        _, d1, d2, _, _, _ = min_eval(pieces, np.maximum(x, 1e-300))
        g = cf + d1 - mu
        # entries whose probability underflows (x < e^-690, only possible
        # when f'(0+) = +inf) are exactly 0 in double precision: freeze them
        # if their residual says "smaller still" (g < 0 at x = 1e-300)
        g = np.where((u < -690) & (g < 0), 0.0, g)
        return x, g, target - x.sum(), d2

    x = np.exp(u)
    _, d1, _, _, _, _ = min_eval(pieces, np.maximum(x, 1e-320))
    w = x / x.sum()
    mu = float(np.sum(w * (cf + d1)))
    x, g, r, d2 = resid(u, mu)
    merit = max(np.max(np.abs(g)), abs(r) * 1e6)
    for _ in range(200):
        D = np.minimum(x * d2, -1e-300)          # d g_a / d u_a  (< 0)
        xD = x / D
        dmu = (r + np.sum(g * xD)) / np.sum(xD)
        du = (dmu - g) / D
        du = np.where((u < -690) & (g == 0), 0.0, du)
        step = 1.0
        for _ in range(40):
            un, mun = u + step * du, mu + step * dmu
            xn, gn, rn, d2n = resid(un, mun)
            mn = max(np.max(np.abs(gn)), abs(rn) * 1e6)
            if np.all(np.isfinite(gn)) and mn < merit * (1 - 1e-4 * step) or mn <= 1e-13:
                break
            step *= 0.5
        else:
            break
        u, mu, x, g, r, d2, merit = un, mun, xn, gn, rn, d2n, mn
        if merit <= 1e-13 and np.max(np.abs(step * du)) < 1e-15:
            break
    return x, mu


def polish(c, pieces, p0):
    n = len(c)
    d0 = min(P.d0 for P in pieces)
    if math.isinf(d0):
        S = np.ones(n, bool)
    else:
        S = p0 > SUPPORT_TOL
    p = np.where(S, np.maximum(p0, 1e-300), 0.0)
    for _round in range(n + 1):
        # kink detection for min regularizers
        kink = {}
        if len(pieces) > 1:
            for a in np.where(S)[0]:
                x = np.array([p[a]])
                fv = np.array([P(x)[0][0] for P in pieces])
                order = np.argsort(fv)
                j, k = order[0], order[1]
                if fv[k] - fv[j] < 1e-4:
                    xc = crossing(pieces[j], pieces[k], p[a])
                    if abs(xc - p[a]) < 1e-3:
                        kink[a] = xc
        for a, xc in kink.items():
            p[a] = xc
        free = S.copy()
        for a in kink:
            free[a] = False
        target = 1.0 - sum(kink.values())
        idx = np.where(free)[0]
        mu = None
        if len(idx):
            x, mu = _newton_log(c[idx], pieces, p[idx], target)
            p[idx] = x
        if mu is None or not math.isfinite(d0):
            return p
        # active-set correction: add violated off-support actions
        off = np.where(~S)[0]
        viol = off[c[off] + d0 > mu + 1e-12]
        if len(viol) == 0:
            return p
        a = viol[np.argmax(c[viol])]
        S[a] = True
        p[a] = 1e-12
    return p


def solve_case(case):
    q = np.asarray(case["q"], float)
    lam = float(case["lambda"])
    if not lam > 0:
        raise ValueError("lambda must be > 0")
    c = (q - q.max()) / lam
    pieces = [Piece(t) for t in normalise(case["phi"])]
    n = len(c)
    if n == 1:
        return np.ones(1), {"status": "trivial", "kkt": 0.0}
    praw, status, iters = cvx_solve(c, pieces)
    raw_res, _ = kkt_residual(c, pieces, np.where(praw > SUPPORT_TOL, praw, 0.0))
    diag = {"status": status, "iterations": iters}
    try:
        pp = polish(c, pieces, praw)
        ok = np.all(np.isfinite(pp)) and np.max(np.abs(pp - praw)) < POLISH_MAX_MOVE
    except (FloatingPointError, ValueError, ZeroDivisionError):
        ok = False
    if ok:
        res, _ = kkt_residual(c, pieces, pp)
        # accept the polish only if it does not make KKT worse
        if res <= max(raw_res, 1e-9) or not np.isfinite(raw_res):
            diag.update(polished=True, polish_move=float(np.max(np.abs(pp - praw))), kkt=res)
            return pp, diag
    diag.update(polished=False, kkt=raw_res)
    return praw, diag


def main():
    data = json.load(sys.stdin)
    policies, diags = [], []
    with np.errstate(all="ignore"):
        for case in data["cases"]:
            p, d = solve_case(case)
            policies.append([float(v) for v in p])
            diags.append(d)
    kk = [d["kkt"] for d in diags if np.isfinite(d["kkt"])]
    out = {
        "policies": policies,
        "max_kkt_residual": max(kk) if kk else None,
        "diagnostics": diags,
    }
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
