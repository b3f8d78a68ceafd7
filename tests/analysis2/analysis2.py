#!/usr/bin/python3
"""A second, independent implementation of `frictris fit --sweep` (spec/ANALYSIS.md 2.0.0).

Written from spec/ANALYSIS.md and spec/FORMATS.md alone (sections "Points, seeds,
windows", "Fits", "`frictris fit`"; FORMATS.md sections 3 and 8), without
reading the C analysis.  Where the spec leaves a choice open, the choice made
here is marked "SPEC-Q n" and listed in README.md.

usage: analysis2.py --sweep DIR [--sweep DIR2 ...] --out OUT [--bootstrap B]
                    [--bootstrap-seed S]

Needs numpy and scipy only (run with /usr/bin/python3).

Diagnostic switches (environment; the defaults are the readings README.md
argues for):
  A2_F1ZERO=unweighted|refuse|refuse_some  F1 on windows with an error <= 0
  A2_F3DET=reported|fit   with --f3-weights reported: which error decides
                          that a resample's F2 "determines" w_c*
  A2_DUMP=FILE            append every resample's quantities to FILE
"""

import argparse
import csv
import io
import math
import os
import sys

import numpy as np
from scipy.optimize import least_squares

NAN = float('nan')
INF = float('inf')


# ---------------------------------------------------------------- utilities

def isnum(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def mean_exact(values):
    """Mean that is exact when every value is the same (a plateau's mean is the
    plateau, 0 - 0 drift is 0), else the correctly rounded sum over n."""
    a = np.asarray(values, dtype=float)
    n = a.size
    if n == 0:
        return NAN
    if np.all(a == a[0]):
        return float(a[0])
    return math.fsum(a.tolist()) / n


def mean_se(values):
    """Mean over seeds and its standard error sd/sqrt(S) (sd with S - 1).
    With one value the error is 0 (no error known)."""
    a = np.asarray(values, dtype=float)
    n = a.size
    m = mean_exact(a)
    if n < 2:
        return m, 0.0
    d = a - m
    if np.all(a == a[0]):
        return m, 0.0
    var = math.fsum((d * d).tolist()) / (n - 1)
    return m, math.sqrt(var) / math.sqrt(n)


def gsl_quantile_sorted(data, f):
    n = len(data)
    if n == 0:
        return NAN
    index = f * (n - 1)
    lhs = int(math.floor(index))
    delta = index - lhs
    if lhs == n - 1:
        return data[lhs]
    return (1 - delta) * data[lhs] + delta * data[lhs + 1]


def fmt(v):
    """%.17g; None / NaN: empty; booleans 0/1; strings as they are (CSV-quoted
    by the writer)."""
    if v is None:
        return ''
    if isinstance(v, bool):
        return '1' if v else '0'
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return ''
        if math.isinf(v):
            return 'inf' if v > 0 else '-inf'
        return '%.17g' % v
    return str(v)


def write_csv(path, header, rows):
    with open(path, 'w', newline='') as f:
        w = csv.writer(f, lineterminator='\n')
        w.writerow(header)
        for r in rows:
            w.writerow([fmt(r.get(h)) for h in header])


# ------------------------------------------------------------- GSL's RNG

class MT19937:
    """gsl_rng_mt19937: init_genrand(s) (s = 0 -> 4357), tempered 32-bit words."""

    def __init__(self, seed):
        if seed == 0:
            seed = 4357
        mt = [0] * 624
        mt[0] = seed & 0xffffffff
        for i in range(1, 624):
            mt[i] = (1812433253 * (mt[i - 1] ^ (mt[i - 1] >> 30)) + i) & 0xffffffff
        self.mt = mt
        self.mti = 624

    def get(self):
        mt = self.mt
        if self.mti >= 624:
            for kk in range(624):
                y = (mt[kk] & 0x80000000) | (mt[(kk + 1) % 624] & 0x7fffffff)
                mt[kk] = mt[(kk + 397) % 624] ^ (y >> 1) ^ (0x9908b0df if y & 1 else 0)
            self.mti = 0
        y = mt[self.mti]
        self.mti += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9d2c5680
        y ^= (y << 15) & 0xefc60000
        y ^= y >> 18
        return y

    def uniform_int(self, n):
        """gsl_rng_uniform_int: min 0, max 0xffffffff."""
        scale = 0xffffffff // n
        while True:
            k = self.get() // scale
            if k < n:
                return k


# ------------------------------------------------------------ reading

def parse_real(s):
    s = s.strip()
    if s == 'inf':
        return INF
    if s.lower().startswith('0x'):
        return float.fromhex(s)
    return float(s)


def read_manifest_scene(d):
    scene = {}
    path = os.path.join(d, 'manifest')
    with open(path) as f:
        for line in f:
            line = line.rstrip('\n')
            if line.startswith('scene '):
                rest = line[len('scene '):]
                k, _, v = rest.partition(' = ')
                scene[k.strip()] = v.strip()
    return scene


def read_trace(path):
    with open(path) as f:
        header = f.readline().rstrip('\n').split(',')
        data = np.loadtxt(f, delimiter=',', ndmin=2, dtype=float)
    cols = {}
    for i, h in enumerate(header):
        cols[h] = data[:, i].copy()
    t = cols['t']
    if t[0] != 0 or np.any(np.diff(t) != 1):
        raise SystemExit('%s: the trace does not count taps from 0 by 1' % path)
    return cols


NAME_OK = set('abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.+-=_')


def run_name_part(s):
    return ''.join(c if c in NAME_OK else '_' for c in s)


class Point:
    pass


def read_sweeps(dirs):
    keys = None
    points = []
    by_key = {}
    base = None
    for d in dirs:
        scene = read_manifest_scene(d)
        if base is None:
            base = scene
        with open(os.path.join(d, 'index.csv'), newline='') as f:
            rows = [r for r in csv.reader(f) if r]
        header = rows[0]
        i_seed = header.index('seed')
        k = header[1:i_seed]
        if keys is None:
            keys = k
        elif keys != k:
            raise SystemExit('%s: not the keys of the first sweep folder' % d)
        i_trace = header.index('trace')
        for r in rows[1:]:
            kv = tuple(r[1:i_seed])
            seed = int(r[i_seed])
            if kv not in by_key:
                p = Point()
                p.keyvals = kv
                p.keys = dict(zip(keys, kv))
                p.name = '_'.join(run_name_part('%s=%s' % (a, b)) for a, b in zip(keys, kv))
                p.seeds = []
                p.traces = []
                by_key[kv] = p
                points.append(p)
            p = by_key[kv]
            if seed in p.seeds:
                raise SystemExit('point %s: seed %d twice' % (p.name, seed))
            p.seeds.append(seed)
            p.traces.append(read_trace(os.path.join(d, r[i_trace])))
    for p in points:
        p.width = int(p.keys['width']) if 'width' in p.keys else int(base.get('width', '40'))
        p.height = int(p.keys['height']) if 'height' in p.keys else int(base.get('height', '40'))
        p.wc = parse_real(p.keys['w_c']) if 'w_c' in p.keys else parse_real(base.get('w_c', '12'))
        p.S = len(p.traces)
        p.T = int(p.traces[0]['t'][-1])
        for tr in p.traces:
            if int(tr['t'][-1]) != p.T:
                raise SystemExit('point %s: traces of different taps' % p.name)
    return keys, points, base


# ------------------------------------------------------------ nonlinear fits

class FitResult:
    def __init__(self):
        self.ok = False          # converged and not degenerate
        self.note = ''
        self.p = None            # natural parameters
        self.err = None
        self.chi2 = NAN
        self.dof = 0
        self.chi2_dof = NAN
        self.weighted = False
        self.determined = False

    def birge(self):
        if isnum(self.chi2_dof) and self.chi2_dof > 1:
            return math.sqrt(self.chi2_dof)
        return 1.0


def nlfit(model, x, y, sigma, starts, logmask, distinct_needed=None, max_nfev=1000,
          zero_policy='unweighted'):
    """Least squares of y = model(q, x) (q internal: logs for logmask), weighted by
    1/sigma^2 when every sigma > 0 (sigma None: unweighted).  Returns FitResult
    with natural parameters and delta-method errors; errors scaled by
    sqrt(chi2/dof) when unweighted."""
    res = FitResult()
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(y)
    npar = len(logmask)
    if n < npar + 1:  # SPEC-Q 5: n > p (chi2/dof needs a degree of freedom)
        res.note = 'refused: too few points for the parameters'
        return res
    need = npar if distinct_needed is None else distinct_needed
    if len(np.unique(x)) < need:
        res.note = 'refused: fewer distinct x than parameters'
        return res
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        res.note = 'refused: a value that is not finite'
        return res
    weighted = sigma is not None
    if weighted:
        s = np.asarray(sigma, float)
        if not np.all(np.isfinite(s)):
            res.note = 'refused: an error that is not finite'
            return res
        if not np.all(s > 0):
            if zero_policy == 'refuse' or (zero_policy == 'refuse_some' and np.any(s > 0)):
                res.note = 'refused: an error <= 0'
                return res
            weighted = False
    if not weighted:
        s = np.ones(n)
    res.weighted = weighted

    memo = [None, None, None]

    def ev(q):
        kq = q.tobytes()
        if memo[0] != kq:
            f, J = model(q, x)
            memo[0], memo[1], memo[2] = kq, (f - y) / s, J / s[:, None]
        return memo

    def fun(q):
        return ev(q)[1]

    def jac(q):
        return ev(q)[2]

    best = None
    with np.errstate(all='ignore'):
        for q0 in starts:
            q0 = np.asarray(q0, float)
            if not np.all(np.isfinite(q0)):
                continue
            try:
                r0 = fun(q0)
                if not np.all(np.isfinite(r0)):
                    continue
                sol = least_squares(fun, q0, jac=jac, method='lm', xtol=1e-10, ftol=1e-12,
                                    gtol=1e-12, max_nfev=max_nfev, x_scale='jac')
            except Exception:
                continue
            if sol.status <= 0 or not np.all(np.isfinite(sol.x)):
                continue
            cost = float(np.sum(sol.fun ** 2))
            if not math.isfinite(cost):
                continue
            if best is None or cost < best[0]:
                best = (cost, sol.x.copy())
    if best is None:
        res.note = 'did not converge from any start'
        return res
    chi2, q = best
    with np.errstate(all='ignore'):
        J = jac(q)
        # covariance (J^T J)^-1 through the SVD of J: positive semi-definite
        # whatever the conditioning; infinite where a singular value is 0.
        try:
            _, sv, Vt = np.linalg.svd(J, full_matrices=False)
            if np.all(sv > 0) and np.all(np.isfinite(sv)):
                cov = (Vt.T / (sv * sv)) @ Vt
            else:
                cov = np.full((npar, npar), INF)
        except np.linalg.LinAlgError:
            cov = np.full((npar, npar), INF)
    dof = n - npar
    res.chi2 = chi2
    res.dof = dof
    res.chi2_dof = chi2 / dof
    if not weighted:
        cov = cov * res.chi2_dof
    with np.errstate(all='ignore'):
        d = np.diag(cov)
        qerr = np.sqrt(d) if np.all(d >= 0) else np.full(npar, NAN)
        p = np.where(logmask, np.exp(q), q)
        perr = np.where(logmask, np.exp(q) * qerr, qerr)
    res.chi2_only = chi2
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(perr))):
        res.note = 'degenerate data'
        res.degenerate = True
        return res
    res.ok = True
    res.p = p
    res.err = perr
    res.q = q
    res.cov = cov
    res.determined = bool(np.all(perr <= np.abs(p)))
    res.note = 'converged' if res.determined else 'converged; a parameter is not determined'
    return res


# F1: rho = r - d / (1 + B ln(1 + t/tau)), q = (r, d, ln B, ln tau)
def f1_model(q, t):
    r, d, lb, lt = q
    B = math.exp(lb)
    tau = math.exp(lt)
    L = np.log1p(t / tau)
    D = 1.0 + B * L
    f = r - d / D
    J = np.empty((len(t), 4))
    J[:, 0] = 1.0
    J[:, 1] = -1.0 / D
    J[:, 2] = d / (D * D) * B * L
    J[:, 3] = d / (D * D) * B * (-t / (tau + t))
    return f, J


def f1_starts(y):
    # SPEC-Q 6: F1's start grid is not given; the F8 rho_inf rule, B and tau
    # over three decades each.
    ymax, ymin = float(np.max(y)), float(np.min(y))
    span = ymax - ymin
    st = []
    for fr in (0.05, 0.5):
        r = ymax + fr * span
        d = r - float(y[0])
        for B in (0.1, 1.0, 10.0):
            for tau in (1.0, 10.0, 100.0):
                st.append((r, d, math.log(B), math.log(tau)))
    return st


F1_ZERO = os.environ.get('A2_F1ZERO', 'unweighted')
F3_DET = os.environ.get('A2_F3DET', 'reported')


def refuse_constant(y):
    """F1 and F8 refuse rho(t) that never changes (ANALYSIS.md F1)."""
    r = FitResult()
    r.note = 'refused: every rho equal'
    return r


def fit_f1(t, y, sigma, zero_policy=None):
    if not float(np.max(y)) - float(np.min(y)) > 1e-12:   # ANALYSIS.md F1: within 1e-12
        return refuse_constant(y)
    return nlfit(f1_model, t, y, sigma, f1_starts(y), np.array([False, False, True, True]),
                 zero_policy=zero_policy or F1_ZERO)


# F8: rho = r - d exp(-(t/tau)^b), q = (r, d, ln tau, ln b)
def f8_model(q, t):
    r, d, lt, lb = q
    b = math.exp(lb)
    pos = t > 0
    lnr = np.zeros_like(t)
    lnr[pos] = np.log(t[pos]) - lt
    u = np.zeros_like(t)
    u[pos] = np.exp(b * lnr[pos])
    E = np.exp(-u)
    f = r - d * E
    J = np.empty((len(t), 4))
    J[:, 0] = 1.0
    J[:, 1] = -E
    J[:, 2] = d * E * (-b * u)
    J[:, 3] = d * E * (u * b * lnr)
    return f, J


def f8_starts(y):
    ymax, ymin = float(np.max(y)), float(np.min(y))
    span = ymax - ymin
    st = []
    for fr in (0.5, 0.05):
        r = ymax + fr * span
        d = r - float(y[0])
        for tau in (10.0, 100.0, 1000.0):
            for b in (0.3, 1.0):
                st.append((r, d, math.log(tau), math.log(b)))
    return st


def fit_f8(t, y, sigma):
    if not float(np.max(y)) - float(np.min(y)) > 1e-12:
        return refuse_constant(y)
    return nlfit(f8_model, t, y, sigma, f8_starts(y), np.array([False, False, True, True]))


# F2: rho_inf = a + b tanh((ln w - ln w*)/s), q = (a, b, ln w*, ln s)
def f2_model(q, w):
    a, b, lw, ls = q
    s = math.exp(ls)
    z = (np.log(w) - lw) / s
    T = np.tanh(z)
    f = a + b * T
    J = np.empty((len(w), 4))
    J[:, 0] = 1.0
    J[:, 1] = T
    J[:, 2] = b * (1 - T * T) * (-1.0 / s)
    J[:, 3] = b * (1 - T * T) * (-z)
    return f, J


def fit_f2(w, y, sigma):
    # SPEC-Q 7: F2's start grid is not given: w* at every distinct w_c and at
    # s in {0.3, 1}, b = +- half the span.
    w = np.asarray(w, float)
    y = np.asarray(y, float)
    ymax, ymin = float(np.max(y)), float(np.min(y))
    a0 = 0.5 * (ymax + ymin)
    b0 = 0.5 * (ymax - ymin)
    if b0 == 0:
        b0 = 1e-3
    lw = np.unique(np.log(w))
    cands = list(lw)
    st = []
    for c in cands:
        for s in (0.3, 1.0):
            for b in (b0, -b0):
                st.append((a0, b, c, math.log(s)))
    return nlfit(f2_model, w, y, sigma, st, np.array([False, False, True, True]))


# F4: R = 1 - (chi/h)(1 - exp(-h/chi)), chi = chi0 u x, q = (ln chi0,)
def f4_model_factory(u, x, h):
    def model(q, idx):
        chi = math.exp(q[0]) * u * x
        z = h / chi
        om = -np.expm1(-z)                 # 1 - exp(-z)
        f = 1.0 - om / z
        # dR/dln chi0 = -z dR/dz, dR/dz = (om - z e^-z)/z^2
        dRdz = (om - z * np.exp(-z)) / (z * z)
        J = (-z * dRdz)[:, None]
        return f, J
    return model


def janssen(chi, h):
    z = h / chi
    return 1.0 - (-math.expm1(-z)) / z


def fit_f4(u, x, h, R, sigma):
    u = np.asarray(u, float)
    x = np.asarray(x, float)
    h = np.asarray(h, float)
    idx = np.arange(len(R), dtype=float)
    model = f4_model_factory(u, x, h)
    # SPEC-Q 8: F4's starts are not given: chi0 over 10^-3 .. 10^4 in its unit.
    st = [(math.log(10.0 ** k),) for k in range(-3, 5)]
    return nlfit(model, idx, R, sigma, st, np.array([True]))


# F5: mu = mu0 + c (rho_inf - rho)^beta, q = (mu0, ln c, beta)
def fit_f5(rho, mu, sigma, rho_inf):
    rho = np.asarray(rho, float)
    mu = np.asarray(mu, float)

    def model(q, r):
        mu0, lc, beta = q
        c = math.exp(lc)
        g = rho_inf - r
        P = np.power(g, beta)
        f = mu0 + c * P
        J = np.empty((len(r), 3))
        J[:, 0] = 1.0
        J[:, 1] = c * P
        J[:, 2] = c * P * np.log(g)
        return f, J
    if len(rho) and np.any(rho >= rho_inf):
        r = FitResult()
        r.note = 'refused: rho >= rho_inf'
        return r
    st = []
    if len(rho):
        gmax = float(np.max(rho_inf - rho))
        mspan = float(np.max(mu) - np.min(mu))
        if mspan <= 0:
            mspan = 1e-3
        for beta in (0.5, 1.0, 2.0, 4.0, 8.0):  # SPEC-Q 9: F5's five starts
            c = mspan / gmax ** beta if gmax > 0 else 1.0
            st.append((float(np.min(mu)), math.log(c), beta))
    return nlfit(model, rho, mu, sigma, st, np.array([False, True, False]))


# ------------------------------------------------------------ linear fits (GSL)

def gsl_wlinear(x, w, y):
    W = wm_x = wm_y = wm_dx2 = wm_dxdy = 0.0
    for xi, wi, yi in zip(x, w, y):
        if wi > 0:
            W += wi
            wm_x += (xi - wm_x) * (wi / W)
            wm_y += (yi - wm_y) * (wi / W)
    W = 0.0
    for xi, wi, yi in zip(x, w, y):
        if wi > 0:
            dx = xi - wm_x
            dy = yi - wm_y
            W += wi
            wm_dx2 += (dx * dx - wm_dx2) * (wi / W)
            wm_dxdy += (dx * dy - wm_dxdy) * (wi / W)
    b = wm_dxdy / wm_dx2
    a = wm_y - wm_x * b
    cov00 = (1 / W) * (1 + wm_x * wm_x / wm_dx2)
    cov11 = 1 / (W * wm_dx2)
    chi2 = sum(wi * (yi - (a + b * xi)) ** 2 for xi, wi, yi in zip(x, w, y) if wi > 0)
    return a, b, cov00, cov11, chi2


def gsl_linear(x, y):
    n = len(x)
    m_x = m_y = m_dx2 = m_dxdy = 0.0
    for i, (xi, yi) in enumerate(zip(x, y)):
        m_x += (xi - m_x) / (i + 1.0)
        m_y += (yi - m_y) / (i + 1.0)
    for i, (xi, yi) in enumerate(zip(x, y)):
        dx = xi - m_x
        dy = yi - m_y
        m_dx2 += (dx * dx - m_dx2) / (i + 1.0)
        m_dxdy += (dx * dy - m_dxdy) / (i + 1.0)
    b = m_dxdy / m_dx2
    a = m_y - m_x * b
    d2 = sum((yi - (a + b * xi)) ** 2 for xi, yi in zip(x, y))
    s2 = d2 / (n - 2.0)
    cov00 = s2 * (1.0 / n) * (1 + m_x * m_x / m_dx2)
    cov11 = s2 * 1.0 / (n * m_dx2)
    return a, b, cov00, cov11, d2


def gsl_wmul(x, w, y):
    W = wm_x = wm_y = wm_dx2 = wm_dxdy = 0.0
    for xi, wi, yi in zip(x, w, y):
        if wi > 0:
            W += wi
            wm_x += (xi - wm_x) * (wi / W)
            wm_y += (yi - wm_y) * (wi / W)
    W = 0.0
    for xi, wi, yi in zip(x, w, y):
        if wi > 0:
            dx = xi - wm_x
            dy = yi - wm_y
            W += wi
            wm_dx2 += (dx * dx - wm_dx2) * (wi / W)
            wm_dxdy += (dx * dy - wm_dxdy) * (wi / W)
    b = (wm_x * wm_y + wm_dxdy) / (wm_x * wm_x + wm_dx2)
    cov = 1 / (W * (wm_x * wm_x + wm_dx2))
    chi2 = sum(wi * (yi - b * xi) ** 2 for xi, wi, yi in zip(x, w, y) if wi > 0)
    return b, cov, chi2


def gsl_mul(x, y):
    n = len(x)
    m_x = m_y = m_dx2 = m_dxdy = 0.0
    for i, (xi, yi) in enumerate(zip(x, y)):
        m_x += (xi - m_x) / (i + 1.0)
        m_y += (yi - m_y) / (i + 1.0)
    for i, (xi, yi) in enumerate(zip(x, y)):
        dx = xi - m_x
        dy = yi - m_y
        m_dx2 += (dx * dx - m_dx2) / (i + 1.0)
        m_dxdy += (dx * dy - m_dxdy) / (i + 1.0)
    b = (m_x * m_y + m_dxdy) / (m_x * m_x + m_dx2)
    d2 = sum((yi - b * xi) ** 2 for xi, yi in zip(x, y))
    s2 = d2 / (n - 1.0)
    cov = s2 * 1.0 / (n * (m_x * m_x + m_dx2))
    return b, cov, d2


class LinResult:
    def __init__(self):
        self.ok = False
        self.note = ''


def line_fit(x, y, sigma, origin):
    """Weighted (1/sigma^2, when every sigma > 0) line through the origin
    (gsl_fit_wmul / gsl_fit_mul) or with an intercept (wlinear / linear)."""
    r = LinResult()
    x = [float(v) for v in x]
    y = [float(v) for v in y]
    n = len(x)
    npar = 1 if origin else 2
    if n < npar + 1:   # SPEC-Q 5
        r.note = 'refused: too few points'
        return r
    if not all(math.isfinite(v) for v in x + y):
        r.note = 'refused: a value that is not finite'
        return r
    if origin and all(v == 0 for v in x):
        r.note = 'refused: every x = 0'
        return r
    if not origin and all(v == x[0] for v in x):
        r.note = 'refused: every x equal'
        return r
    weighted = sigma is not None and all(math.isfinite(s) and s > 0 for s in sigma)
    r.weighted = weighted
    with np.errstate(all='ignore'):
        if origin:
            if weighted:
                b, cov, chi2 = gsl_wmul(x, [1 / (s * s) for s in sigma], y)
            else:
                b, cov, chi2 = gsl_mul(x, y)
            r.slope, r.slope_err = b, math.sqrt(cov) if cov >= 0 else NAN
            r.intercept, r.intercept_err = 0.0, 0.0
        else:
            if weighted:
                a, b, c00, c11, chi2 = gsl_wlinear(x, [1 / (s * s) for s in sigma], y)
            else:
                a, b, c00, c11, chi2 = gsl_linear(x, y)
            r.slope, r.slope_err = b, math.sqrt(c11) if c11 >= 0 else NAN
            r.intercept, r.intercept_err = a, math.sqrt(c00) if c00 >= 0 else NAN
    r.chi2 = chi2
    r.dof = n - npar
    r.chi2_dof = chi2 / r.dof
    vals = [r.slope, r.slope_err, r.intercept, r.intercept_err, r.chi2_dof]
    if not all(math.isfinite(v) for v in vals):
        r.note = 'degenerate data'
        return r
    r.ok = True
    r.n = n
    return r


def birge_of(chi2_dof):
    if isnum(chi2_dof) and chi2_dof > 1:
        return math.sqrt(chi2_dof)
    return 1.0


# ------------------------------------------------------------ per point

def windows_of(T):
    """A1: t = 0 alone, then window k: t in [10^(k/10), 10^((k+1)/10)), empty
    windows skipped.  Returns a list of index arrays (t values)."""
    ks = {}
    order = []
    for t in range(1, T + 1):
        k = int(math.floor(10.0 * math.log10(t)))
        # guard the floating log against the exact boundaries
        while t < 10.0 ** (k / 10.0):
            k -= 1
        while t >= 10.0 ** ((k + 1) / 10.0):
            k += 1
        if k not in ks:
            ks[k] = []
            order.append(k)
        ks[k].append(t)
    wins = [np.array([0])] + [np.array(ks[k]) for k in order]
    return wins


def prepare_point(p):
    """Per-seed quantities every resample reuses."""
    T = p.T
    p.wins = windows_of(T)
    p.win_t = np.array([float(np.mean(w)) for w in p.wins])   # SPEC-Q 3: a window's t
    tt = np.arange(T + 1)
    late = tt[10 * tt >= 9 * T]              # SPEC-Q 2: the last tenth: t >= 9T/10 (as the C)
    p.late_idx = late
    has = lambda c: all(c in tr for tr in p.traces)
    p.has = {c: has(c) for c in ('rho', 'mu', 'R', 'phi', 'N', 'mu_pile')}
    S = p.S
    p.seed_win = np.array([[mean_exact(tr['rho'][w]) for w in p.wins] for tr in p.traces])
    if p.has['mu']:
        p.seed_win_mu = np.array([[mean_exact(tr['mu'][w]) for w in p.wins] for tr in p.traces])
    p.seed_late = {}
    for c in ('rho', 'mu', 'R', 'phi'):
        if p.has[c]:
            p.seed_late[c] = np.array([mean_exact(tr[c][late]) for tr in p.traces])
    if p.has['N']:
        p.seed_Nlast = np.array([tr['N'][-1] for tr in p.traces])
    # A5
    if T >= 8:
        m1i = tt[(2 * tt > T) & (4 * tt <= 3 * T)]
        m2i = tt[4 * tt > 3 * T]
        p.seed_drift = np.array([mean_exact(tr['rho'][m2i]) - mean_exact(tr['rho'][m1i])
                                 for tr in p.traces])
    else:
        p.seed_drift = None
    assert p.seed_win.shape[0] == S


class PStat:
    pass


_T95 = {}


def t95(k):
    """gsl_cdf_tdist_Pinv(0.95, k)."""
    if k not in _T95:
        from scipy.stats import t as student_t
        _T95[k] = float(student_t.ppf(0.95, k))
    return _T95[k]


_T68 = {}


def t68(k):
    """gsl_cdf_tdist_Pinv(0.8413447460685429, k): Student's t at Phi(1)."""
    if k not in _T68:
        from scipy.stats import t as student_t
        _T68[k] = float(student_t.ppf(0.8413447460685429, k))
    return _T68[k]


def point_stats(p, picks, want_f1_always):
    """A1, A2, A5 and F1 on the seeds `picks` (sorted indices, may repeat)."""
    s = PStat()
    S = len(picks)
    W = p.seed_win[picks, :]
    vals = []
    errs = []
    for k in range(W.shape[1]):
        m, e = mean_se(W[:, k])
        vals.append(m)
        errs.append(e)
    s.win_val = np.array(vals)
    s.win_err = np.array(errs)
    s.late = {}
    for c, arr in p.seed_late.items():
        s.late[c] = mean_se(arr[picks])
    s.N = mean_exact(p.seed_Nlast[picks]) if p.has['N'] else NAN
    rho_late, rho_late_err = s.late['rho']
    # A5
    s.drift = s.drift_err = NAN
    s.saturated = False
    if p.seed_drift is not None:
        d = p.seed_drift[picks]
        s.drift, s.drift_err = mean_se(d)
        # saturated unless d > t95(S - 1) d_err (one-sided Student); one seed:
        # unless d(1) > 0
        if S == 1:
            s.saturated = not (d[0] > 0)
        else:
            s.saturated = not (s.drift > t95(S - 1) * s.drift_err)
    s.f1 = None
    if want_f1_always or not s.saturated:
        s.f1 = fit_f1(p.win_t, s.win_val, s.win_err if S > 1 else None)
    if s.saturated:
        # A5 rule 1: the plateau, its error rho_late_err t68(S - 1), the
        # half-width of a 68.3% interval (ANALYSIS.md 2.0.0)
        s.rule = 'plateau'
        s.rho_inf = rho_late
        s.rho_inf_err = rho_late_err * t68(S - 1) if S > 1 else NAN
        s.fit_err, s.birge = s.rho_inf_err, 1.0
    elif (s.f1 is not None and s.f1.ok and
          all(float(s.f1.err[j]) < abs(float(s.f1.p[j])) for j in range(4)) and
          rho_late - 2 * rho_late_err <= s.f1.p[0] <= 1.0 and
          s.f1.err[0] * s.f1.birge() <= (1.0 - rho_late) / 2.0):
        # A5 rule 2: F1 determines every parameter; its error scaled by
        # F1's Birge ratio (ANALYSIS.md 2.0.0)
        s.rule = 'F1'
        s.rho_inf, s.rho_inf_err = float(s.f1.p[0]), float(s.f1.err[0]) * s.f1.birge()
        s.fit_err, s.birge = s.rho_inf_err, 1.0
    else:
        s.rule = 'unresolved'
        s.rho_inf = s.rho_inf_err = NAN
        s.fit_err, s.birge = NAN, 1.0
    # h: N / (rho_late L), or H without N (F7)
    if p.has['N'] and rho_late > 0:
        s.h = s.N / (rho_late * p.width)
    else:
        s.h = float(p.height)
    return s


# ------------------------------------------------------------ duplicates (D)

def find_duplicates(keys, points):
    if 'w_c' not in keys:
        return
    iw = keys.index('w_c')
    inf_pts = {}
    for p in points:
        if math.isinf(p.wc):
            inf_pts[p.keyvals[:iw] + p.keyvals[iw + 1:]] = p
    for p in points:
        p.duplicate = False
        if math.isinf(p.wc) or not p.has['phi']:
            continue
        q = inf_pts.get(p.keyvals[:iw] + p.keyvals[iw + 1:])
        if q is None:
            continue
        if not all(np.all(tr['phi'] == 0) for tr in p.traces):
            continue
        if sorted(p.seeds) != sorted(q.seeds):    # SPEC-Q 10
            continue
        same = True
        for sd, tr in zip(p.seeds, p.traces):
            tq = q.traces[q.seeds.index(sd)]
            for c in ('rho', 'mu'):
                if (c in tr) != (c in tq):
                    same = False
                elif c in tr and not (len(tr[c]) == len(tq[c]) and np.array_equal(tr[c], tq[c])):
                    same = False
        p.duplicate = same


# ------------------------------------------------------------ the sweep

def boxes_of(points):
    boxes = []
    seen = {}
    for i, p in enumerate(points):
        b = (p.width, p.height)
        if b not in seen:
            seen[b] = len(boxes)
            boxes.append(b)
    return boxes


def f3_apply(out, boxes, has_height, has_width, sigma_of, determine_by=None):
    """F3 over the boxes with H = W (or no height key) whose F2 determines
    w_c* (its error below w_c*).  sigma_of: box -> the weight's error; None:
    F2's fit error scaled by its Birge ratio (F3's paragraph).
    determine_by: box -> the error that decides "determines" (None: the
    fit error of this analysis' F2)."""
    f3b = []
    for b in boxes:
        r = out['box'][b]
        sq = (not has_height) or (not has_width) or b[0] == b[1]   # SPEC-Q 11
        if not (sq and math.isfinite(r['wc_star'])):
            continue
        f2 = r['f2']
        # ANALYSIS.md 2.0.0: F2 determines every parameter (a, b, w_c*, s:
        # each error below the value's size)
        if f2.ok and all(float(f2.err[j]) < abs(float(f2.p[j])) for j in range(4)):
            f3b.append(b)
    out['f3_boxes'] = f3b
    xs = [float(b[0]) for b in f3b]
    ys = [out['box'][b]['wc_star'] for b in f3b]
    if sigma_of is None:
        sig = [out['box'][b]['wc_star_fit_err'] * out['box'][b]['f2'].birge() for b in f3b]
    else:
        sig = [sigma_of(b) for b in f3b]
    out['f3_sigma'] = dict(zip(f3b, sig))
    out['f3o'] = line_fit(xs, ys, sig, True)
    out['f3l'] = line_fit(xs, ys, sig, False)


def f3_quantities(sa):
    return {'F3_slope_origin': sa['f3o'].slope if sa['f3o'].ok else NAN,
            'F3_intercept': sa['f3l'].intercept if sa['f3l'].ok else NAN,
            'F3_slope': sa['f3l'].slope if sa['f3l'].ok else NAN}


def sweep_analysis(points, stats, boxes, has_height, has_width, rise_pts=None):
    """F2 per box, the rise, F3, F4, F7 on the point statistics `stats`.
    rise_pts: box -> the rise's two points, chosen on every seed (the full
    analysis, ANALYSIS.md "The rise"); None: choose them here."""
    out = {'box': {}, 'rise_pts': {}}
    for b in boxes:
        bi = [i for i, p in enumerate(points) if (p.width, p.height) == b]
        r = {'idx': bi}
        # F2
        take = [i for i in bi if math.isfinite(points[i].wc) and points[i].wc > 0 and
                not points[i].duplicate and stats[i].rule != 'unresolved']
        r['f2_take'] = take
        w = [points[i].wc for i in take]
        y = [stats[i].rho_inf for i in take]
        e = [stats[i].rho_inf_err for i in take]
        if len(take) >= 1:
            r['f2'] = fit_f2(w, y, e)
        else:
            r['f2'] = FitResult()
            r['f2'].note = 'refused: no point'
        f2 = r['f2']
        if f2.ok:
            r['wc_star'] = float(f2.p[2])
            r['wc_star_fit_err'] = float(f2.err[2])
        else:
            r['wc_star'] = NAN
            r['wc_star_fit_err'] = NAN
        # the rise
        infp = [i for i in bi if math.isinf(points[i].wc) and stats[i].rule != 'unresolved']
        fin = [i for i in bi if math.isfinite(points[i].wc) and not points[i].duplicate and
               stats[i].rule != 'unresolved']
        r['rise'] = r['rise_fit_err'] = NAN
        if rise_pts is None:
            pair = (infp[0], min(fin, key=lambda i: points[i].wc)) if infp and fin else None
        else:
            pair = rise_pts.get(b)
        out['rise_pts'][b] = pair
        if pair is not None and all(stats[i].rule != 'unresolved' for i in pair):
            i_inf, i_min = pair
            A, eA = stats[i_inf].rho_inf, stats[i_inf].rho_inf_err
            Bv, eB = stats[i_min].rho_inf, stats[i_min].rho_inf_err
            r['rise'] = A / Bv - 1.0
            r['rise_fit_err'] = math.sqrt((eA / Bv) ** 2 + (A * eB / (Bv * Bv)) ** 2)
        out['box'][b] = r
    # F3: boxes with H = W (or no height key) whose F2 determines w_c*
    f3_apply(out, boxes, has_height, has_width, None)
    # x per point
    xs_pt = []
    for i, p in enumerate(points):
        ws = out['box'][(p.width, p.height)]['wc_star']
        xs_pt.append(p.wc / ws if math.isfinite(ws) else NAN)
    out['x'] = xs_pt
    # F4
    f4i = [i for i, p in enumerate(points) if math.isfinite(p.wc) and not p.duplicate and
           isnum(xs_pt[i]) and 1 <= xs_pt[i] <= 3 and 'R' in stats[i].late and stats[i].h > 0]
    out['f4_idx'] = f4i
    R = [stats[i].late['R'][0] for i in f4i]
    Re = [stats[i].late['R'][1] for i in f4i]
    pos = [v for v in Re if v > 0]
    floored = 0
    weighted = bool(pos)
    if weighted:
        fl = min(pos)
        sig4 = []
        for v in Re:
            if v > 0:
                sig4.append(v)
            else:
                sig4.append(fl)
                floored += 1
    else:
        sig4 = None
    out['F4_floored'] = floored
    out['F4_weighted'] = weighted
    out['F4_points'] = len(f4i)
    out['f4'] = {}
    for unit in ('rows', 'H', 'W'):
        if not f4i or all(v == 0 for v in R):
            fr = FitResult()
            fr.note = 'refused: every R = 0' if f4i else 'refused: no point'
        else:
            u = [1.0 if unit == 'rows' else float(points[i].height if unit == 'H' else points[i].width)
                 for i in f4i]
            fr = fit_f4(u, [xs_pt[i] for i in f4i], [stats[i].h for i in f4i], R, sig4)
        out['f4'][unit] = fr
    # F7
    f7i = [i for i, p in enumerate(points) if math.isfinite(p.wc) and not p.duplicate and
           isnum(xs_pt[i]) and xs_pt[i] >= 1 and 'R' in stats[i].late and stats[i].late['R'][0] > 0]
    out['f7_idx'] = f7i
    lx = [math.log(xs_pt[i]) for i in f7i]
    lR = [math.log(stats[i].late['R'][0]) for i in f7i]
    rel = [stats[i].late['R'][1] / stats[i].late['R'][0] for i in f7i]
    out['f7'] = line_fit(lx, lR, rel, False)
    z = [stats[i].h / (2 * xs_pt[i]) for i in f7i]
    Rv = [stats[i].late['R'][0] for i in f7i]
    Rs = [stats[i].late['R'][1] for i in f7i]
    out['f7c'] = line_fit(z, Rv, Rs, True)
    return out


def quantities(points, stats, sa):
    """The bootstrapped quantities of one analysis, NaN where not computed."""
    q = {}
    for i in range(len(points)):
        q[('rho_inf', i)] = stats[i].rho_inf if stats[i].rule != 'unresolved' else NAN
    for b, r in sa['box'].items():
        q[('wc_star', b)] = r['wc_star']
        q[('rise', b)] = r['rise']
    q.update(f3_quantities(sa))
    for unit in ('rows', 'H', 'W'):
        f = sa['f4'][unit]
        q['F4_chi0_' + unit] = float(f.p[0]) if f.ok else NAN
    q['F7_slope'] = sa['f7'].slope if sa['f7'].ok else NAN
    return q


# ------------------------------------------------------------ F8

def f8_point(p, st):
    row = {'point': p.name}
    sig = st.win_err if p.S > 1 else None
    f8 = fit_f8(p.win_t, st.win_val, sig)
    # ANALYSIS.md F8 (a): a law's numbers only where it determines every
    # parameter (each error below the value's size)
    det = lambda r: (r is not None and r.ok and
                     all(float(r.err[j]) < abs(float(r.p[j])) for j in range(len(r.p))))
    row['f1_chi2'] = st.f1.chi2 if det(st.f1) else NAN
    if det(f8):
        row['f8_chi2'] = f8.chi2
        row['f8_rho_inf'] = float(f8.p[0])
        row['f8_rho_inf_err'] = float(f8.err[0])
        row['f8_b'] = float(np.exp(f8.q[3]))
        row['f8_tau'] = float(np.exp(f8.q[2]))
    d_aic = []
    for si in range(p.S):
        y = p.seed_win[si]
        r = p.traces[si]['rho']
        if np.all(r == r[0]):       # a frozen run: rho(t) the same at every t
            continue
        a = fit_f1_rss(p.win_t, y)
        b = fit_f8_rss(p.win_t, y)
        if a is None or b is None:
            continue
        n = len(y)
        if not (a > 0 and b > 0):
            continue          # ANALYSIS.md F8 (b): an RSS of 0 is no ratio: not compared
        aic1 = n * math.log(a / n) + 8
        aic8 = n * math.log(b / n) + 8
        d_aic.append(aic1 - aic8)
    row['seeds_compared'] = len(d_aic)
    row['f8_better'] = sum(1 for v in d_aic if v > 2)
    row['f1_better'] = sum(1 for v in d_aic if v < -2)
    row['neither'] = len(d_aic) - row['f8_better'] - row['f1_better']
    row['median_dAIC'] = gsl_quantile_sorted(sorted(d_aic), 0.5) if d_aic else NAN
    return row


def fit_f1_rss(t, y):
    r = fit_f1(t, y, None)
    # SPEC-Q 12: a law "converges" on a seed when the optimiser converged,
    # whatever its covariance (only the RSS is used)
    return r.chi2 if (r.ok or getattr(r, 'degenerate', False)) else None


def fit_f8_rss(t, y):
    r = fit_f8(t, y, None)
    return r.chi2 if (r.ok or getattr(r, 'degenerate', False)) else None


# ------------------------------------------------------------ main

def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument('--sweep', action='append', required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--bootstrap', type=int, default=0)
    ap.add_argument('--bootstrap-seed', type=int, default=1)
    ap.add_argument('--f3-weights', choices=('reported', 'fit'), default='fit',
                    help="F3's weights: the reported w_c* errors (the change log, the C) "
                    "or F2's Birge-scaled fit errors (F3's paragraph)")
    a = ap.parse_args(argv)

    keys, points, base = read_sweeps(a.sweep)
    has_height = 'height' in keys
    has_width = 'width' in keys
    for p in points:
        prepare_point(p)
    find_duplicates(keys, points)
    for p in points:
        if not hasattr(p, 'duplicate'):
            p.duplicate = False
    boxes = boxes_of(points)

    full = [point_stats(p, list(range(p.S)), True) for p in points]
    sa = sweep_analysis(points, full, boxes, has_height, has_width)
    q_full = quantities(points, full, sa)

    # A6
    B = a.bootstrap
    samples = {k: [] for k in q_full}
    resample_sa = []
    if B > 0:
        rng = MT19937(a.bootstrap_seed)
        cache = {}
        for b in range(B):
            st = []
            for i, p in enumerate(points):
                picks = sorted(rng.uniform_int(p.S) for _ in range(p.S))
                key = (i, tuple(picks))
                if key not in cache:
                    cache[key] = point_stats(p, picks, False)
                st.append(cache[key])
            sab = sweep_analysis(points, st, boxes, has_height, has_width,
                                 rise_pts=sa['rise_pts'])
            qb = quantities(points, st, sab)
            if os.environ.get('A2_DUMP'):
                with open(os.environ['A2_DUMP'], 'a') as df:
                    df.write(repr((b, {str(k): v for k, v in qb.items()},
                                   [(i, list(sab['f7_idx']))],
                                   [(points[i].name, st[i].late.get('R')) for i in sab['f7_idx']]))
                             + '\n')
            for k, v in qb.items():
                if isnum(v):
                    samples[k].append(v)
            resample_sa.append(sab)

    def boot(k):
        if B == 0:
            return NAN, NAN, NAN, None, NAN      # no bootstrap: not measured
        v = sorted(samples[k])
        if not v:
            return NAN, NAN, NAN, 0, NAN
        lo = gsl_quantile_sorted(v, 0.16)
        med = gsl_quantile_sorted(v, 0.5)
        hi = gsl_quantile_sorted(v, 0.84)
        return med, lo, hi, len(v), 0.5 * (hi - lo)

    def reported(fit_err, birge, k):
        if not isnum(fit_err):
            return NAN
        e = fit_err * birge
        if B > 0:
            be = boot(k)[4]
            if isnum(be):
                e = max(e, be)
        return e

    # F3 in every resample: the full data's boxes and weights (Birge-scaled
    # F2 errors), a value only when every one of those boxes has a w_c*
    # there (ANALYSIS.md F3, 2.0.0)
    for k in ('F3_slope_origin', 'F3_intercept', 'F3_slope'):
        samples[k] = []
    f3b_full, f3s_full = list(sa['f3_boxes']), dict(sa['f3_sigma'])
    for sab in resample_sa:
        if all(isnum(sab['box'][b]['wc_star']) for b in f3b_full):
            xs = [float(b[0]) for b in f3b_full]
            ys = [sab['box'][b]['wc_star'] for b in f3b_full]
            sig = [f3s_full[b] for b in f3b_full]
            o, l = line_fit(xs, ys, sig, True), line_fit(xs, ys, sig, False)
            for k, v in (('F3_slope_origin', o.slope if o.ok else NAN),
                         ('F3_intercept', l.intercept if l.ok else NAN),
                         ('F3_slope', l.slope if l.ok else NAN)):
                if isnum(v):
                    samples[k].append(v)
    if a.f3_weights == 'reported':
        # F3 weighted by the reported errors of w_c* (ANALYSIS.md's change log,
        # and the C program): the full data's, in the full analysis and in
        # every resample alike (SPEC-Q 17)
        rep = {b: reported(sa['box'][b]['wc_star_fit_err'], sa['box'][b]['f2'].birge(),
                           ('wc_star', b)) for b in boxes}
        f3_apply(sa, boxes, has_height, has_width, lambda b: rep[b])
        for k in ('F3_slope_origin', 'F3_intercept', 'F3_slope'):
            samples[k] = []
        for sab in resample_sa:
            f3_apply(sab, boxes, has_height, has_width, lambda b: rep[b],
                     determine_by=(lambda b: rep[b]) if F3_DET == 'reported' else None)
            for k, v in f3_quantities(sab).items():
                if isnum(v):
                    samples[k].append(v)

    os.makedirs(a.out, exist_ok=True)

    # points.csv
    header = (['point'] + keys +
              ['n_seeds', 'n_taps', 'rho_inf', 'rho_inf_err', 'rho_inf_rule', 'saturated', 'drift',
               'drift_err', 'duplicate', 'f1_rho_inf', 'f1_rho_inf_err', 'drho', 'drho_err', 'B',
               'B_err', 'tau', 'tau_err', 'f1_chi2_dof', 'rho_late', 'rho_late_err', 'R_late',
               'R_late_err', 'phi_late', 'phi_late_err', 'mu_late', 'mu_late_err', 'mu_0', 'mu_0_err',
               'c', 'c_err', 'beta', 'beta_err', 'wc_star', 'x', 'f2_pull', 'rho_inf_boot_median',
               'rho_inf_boot_lo', 'rho_inf_boot_hi', 'rho_inf_boot_n', 'rho_inf_reported_err',
               'f1_note'])
    rows = []
    for i, p in enumerate(points):
        s = full[i]
        r = {'point': p.name}
        r.update(p.keys)
        r['n_seeds'] = p.S
        r['n_taps'] = p.T
        r['rho_inf_rule'] = s.rule
        if s.rule != 'unresolved':
            r['rho_inf'] = s.rho_inf
            r['rho_inf_err'] = s.rho_inf_err          # A5's (rule 2: Birge-scaled)
            r['rho_inf_reported_err'] = reported(s.fit_err, s.birge, ('rho_inf', i))
        r['saturated'] = bool(s.saturated)
        r['drift'] = s.drift
        r['drift_err'] = s.drift_err
        r['duplicate'] = bool(p.duplicate)
        f1 = s.f1
        if f1 is not None and f1.ok:
            for j, (nm, ne) in enumerate((('f1_rho_inf', 'f1_rho_inf_err'), ('drho', 'drho_err'),
                                          ('B', 'B_err'), ('tau', 'tau_err'))):
                r[nm] = float(f1.p[j])
                r[ne] = float(f1.err[j])
            r['f1_chi2_dof'] = f1.chi2_dof
        r['f1_note'] = f1.note if f1 is not None else ''
        for c, nm in (('rho', 'rho_late'), ('R', 'R_late'), ('phi', 'phi_late'), ('mu', 'mu_late')):
            if c in s.late:
                r[nm] = s.late[c][0]
                r[nm + '_err'] = s.late[c][1]
        # F5 on A3's data
        if s.rule != 'unresolved' and p.has['mu']:
            # A3: below rho_inf by more than 1e-12 (ANALYSIS.md A3)
            sel = [k for k in range(len(p.wins))
                   if p.wins[k][0] >= 1 and s.rho_inf - s.win_val[k] > 1e-12]
            if sel:
                Mu = p.seed_win_mu[:, sel]
                mus = [mean_se(Mu[:, j]) for j in range(len(sel))]
                f5 = fit_f5(s.win_val[sel], [m for m, _ in mus],
                            [e for _, e in mus] if p.S > 1 else None, s.rho_inf)
                if f5.ok:
                    r['mu_0'], r['c'], r['beta'] = [float(v) for v in f5.p]
                    r['mu_0_err'], r['c_err'], r['beta_err'] = [float(v) for v in f5.err]
        br = sa['box'][(p.width, p.height)]
        if isnum(br['wc_star']):
            r['wc_star'] = br['wc_star']
            r['x'] = sa['x'][i]
        if i in br['f2_take'] and br['f2'].ok and s.rho_inf_err > 0:
            law = float(f2_model(br['f2'].q, np.array([p.wc]))[0][0])
            r['f2_pull'] = (s.rho_inf - law) / s.rho_inf_err     # SPEC-Q 4
        med, lo, hi, n, _ = boot(('rho_inf', i))
        r['rho_inf_boot_median'], r['rho_inf_boot_lo'], r['rho_inf_boot_hi'] = med, lo, hi
        r['rho_inf_boot_n'] = n
        rows.append(r)
    write_csv(os.path.join(a.out, 'points.csv'), header, rows)

    # thresholds.csv
    th = ['width', 'height', 'points', 'a', 'a_err', 'b', 'b_err', 'wc_star', 'wc_star_fit_err', 's',
          's_err', 'chi2_dof', 'wc_star_err', 'wc_star_boot_median', 'wc_star_boot_lo',
          'wc_star_boot_hi', 'wc_star_boot_n', 'f3_pull', 'rise', 'rise_fit_err', 'rise_err',
          'rise_boot_median', 'rise_boot_lo', 'rise_boot_hi', 'rise_boot_n', 'note']
    trows = []
    f3o = sa['f3o']
    for b in boxes:
        br = sa['box'][b]
        r = {'width': b[0] if has_width else None, 'height': b[1] if has_height else None}
        r['points'] = len(br['f2_take'])
        f2 = br['f2']
        if f2.ok:
            r['a'], r['b'], r['wc_star'], r['s'] = [float(v) for v in f2.p]
            r['a_err'], r['b_err'], r['wc_star_fit_err'], r['s_err'] = [float(v) for v in f2.err]
            r['chi2_dof'] = f2.chi2_dof
            r['wc_star_err'] = reported(br['wc_star_fit_err'], f2.birge(), ('wc_star', b))
        r['note'] = f2.note
        med, lo, hi, n, _ = boot(('wc_star', b))
        r['wc_star_boot_median'], r['wc_star_boot_lo'], r['wc_star_boot_hi'] = med, lo, hi
        r['wc_star_boot_n'] = n
        if f3o.ok and b in sa['f3_boxes']:
            r['f3_pull'] = (br['wc_star'] - f3o.slope * b[0]) / sa['f3_sigma'][b]
        r['rise'] = br['rise']
        r['rise_fit_err'] = br['rise_fit_err']
        r['rise_err'] = reported(br['rise_fit_err'], 1.0, ('rise', b))
        med, lo, hi, n, _ = boot(('rise', b))
        r['rise_boot_median'], r['rise_boot_lo'], r['rise_boot_hi'] = med, lo, hi
        r['rise_boot_n'] = n
        trows.append(r)
    write_csv(os.path.join(a.out, 'thresholds.csv'), th, trows)

    # summary.txt
    lines = []

    def put(k, v):
        lines.append('%s %s' % (k, fmt(v)))
    put('points', len(points))
    put('boxes_with_wc_star', sum(1 for b in boxes if isnum(sa['box'][b]['wc_star'])))
    put('saturated', sum(1 for s in full if s.saturated))
    put('unresolved', sum(1 for s in full if s.rule == 'unresolved'))
    put('duplicates', sum(1 for p in points if p.duplicate))
    put('bootstrap', B)
    f3l = sa['f3l']
    qs = [('F3_slope_origin', f3o.ok and f3o.slope, f3o.ok and f3o.slope_err, f3o.ok and f3o.chi2_dof),
          ('F3_intercept', f3l.ok and f3l.intercept, f3l.ok and f3l.intercept_err, f3l.ok and f3l.chi2_dof),
          ('F3_slope', f3l.ok and f3l.slope, f3l.ok and f3l.slope_err, f3l.ok and f3l.chi2_dof)]
    for unit in ('rows', 'H', 'W'):
        f = sa['f4'][unit]
        qs.append(('F4_chi0_' + unit, f.ok and float(f.p[0]), f.ok and float(f.err[0]),
                   f.ok and f.chi2_dof))
    f7 = sa['f7']
    qs.append(('F7_slope', f7.ok and f7.slope, f7.ok and f7.slope_err, f7.ok and f7.chi2_dof))
    for name, v, e, cd in qs:
        ok = v is not False
        put(name, v if ok else None)
        put(name + '_fit_err', e if ok else None)
        put(name + '_chi2_dof', cd if ok else None)
        put(name + '_err', reported(e, birge_of(cd), name) if ok else None)
        med, lo, hi, n, _ = boot(name)
        put(name + '_boot_median', med)
        put(name + '_boot_lo', lo)
        put(name + '_boot_hi', hi)
        put(name + '_boot_n', n)
    put('F3_boxes', len(sa['f3_boxes']))
    put('F4_points', sa['F4_points'])
    put('F4_floored', sa['F4_floored'])
    put('F4_weighted', bool(sa['F4_weighted']))
    put('F7_points', len(sa['f7_idx']))
    f7c = sa['f7c']
    chi0_f7 = NAN
    if f7c.ok and f7c.slope > 0:
        chi0_f7 = 1.0 / f7c.slope
        birge = math.sqrt(f7c.chi2_dof)
        put('F7_chi0', chi0_f7)
        put('F7_chi0_err', f7c.slope_err / f7c.slope ** 2 * max(1.0, birge))
        put('F7_birge', max(1.0, birge))  # SPEC-Q 13: A6's Birge ratio max(1, sqrt(chi2/dof))
    else:
        put('F7_chi0', None)
        put('F7_chi0_err', None)
        put('F7_birge', None)
    with open(os.path.join(a.out, 'summary.txt'), 'w') as f:
        f.write('\n'.join(lines) + '\n')

    # laws.csv (F8)
    lh = ['point', 'seeds_compared', 'f8_better', 'f1_better', 'neither', 'median_dAIC', 'f1_chi2',
          'f8_chi2', 'f8_rho_inf', 'f8_rho_inf_err', 'f8_b', 'f8_tau']
    write_csv(os.path.join(a.out, 'laws.csv'), lh, [f8_point(p, full[i]) for i, p in enumerate(points)])

    # walls.csv
    f4r = sa['f4']['rows']
    wh = ['point', 'width', 'height', 'w_c', 'x', 'R_late', 'R_late_err', 'h', 'R_janssen_chi0_1',
          'R_F4', 'R_F7', 'duplicate']
    wrows = []
    for i, p in enumerate(points):
        s = full[i]
        r = {'point': p.name, 'width': p.width, 'height': p.height, 'w_c': p.wc,
             'duplicate': bool(p.duplicate), 'h': s.h}
        if 'R' in s.late:
            r['R_late'], r['R_late_err'] = s.late['R']
        x = sa['x'][i]
        if not math.isnan(x):
            r['x'] = x
            if math.isinf(x):                       # SPEC-Q 14: chi = inf, R = 0
                r['R_janssen_chi0_1'] = 0.0
                if f4r.ok:
                    r['R_F4'] = 0.0
                if isnum(chi0_f7):
                    r['R_F7'] = 0.0
            elif x > 0:
                r['R_janssen_chi0_1'] = janssen(x, s.h)
                if f4r.ok:
                    r['R_F4'] = janssen(float(f4r.p[0]) * x, s.h)
                if isnum(chi0_f7):
                    r['R_F7'] = s.h / (2 * chi0_f7 * x)
        wrows.append(r)
    write_csv(os.path.join(a.out, 'walls.csv'), wh, wrows)

    # walls_at_threshold.csv
    ah = ['width', 'height', 'wc_star', 'R', 'R_err', 'h', 'R_janssen_chi0_1', 'x_zero']
    arows = []
    for b in boxes:
        br = sa['box'][b]
        ws = br['wc_star']
        if not isnum(ws):
            continue
        r = {'width': b[0] if has_width else None, 'height': b[1] if has_height else None,
             'wc_star': ws}
        cand = [i for i in br['idx'] if math.isfinite(points[i].wc) and points[i].wc > 0 and
                not points[i].duplicate and 'R' in full[i].late]
        cand.sort(key=lambda i: points[i].wc)
        # SPEC-Q 15: "the box's two nearest points": the two neighbours that
        # bracket w_c*, or the two nearest in ln w_c at either end.
        if len(cand) >= 2:
            lw = [math.log(points[i].wc) for i in cand]
            l0 = math.log(ws)
            j = 0
            while j + 2 < len(cand) and lw[j + 1] < l0:
                j += 1
            i0, i1 = cand[j], cand[j + 1]
            f = (l0 - lw[j]) / (lw[j + 1] - lw[j])
            R0, R1 = full[i0].late['R'], full[i1].late['R']
            r['R'] = R0[0] + f * (R1[0] - R0[0])
            r['R_err'] = R0[1] + f * (R1[1] - R0[1])
            r['h'] = full[i0].h + f * (full[i1].h - full[i0].h)
            r['R_janssen_chi0_1'] = janssen(1.0, r['h'])
        # x_zero
        fin = [i for i in br['idx'] if math.isfinite(points[i].wc) and not points[i].duplicate and
               'R' in full[i].late]
        fin.sort(key=lambda i: points[i].wc)
        xz = NAN
        for j in range(len(fin) - 1, -1, -1):
            if full[fin[j]].late['R'][0] == 0:
                xz = points[fin[j]].wc / ws
            else:
                break
        r['x_zero'] = xz
        arows.append(r)
    write_csv(os.path.join(a.out, 'walls_at_threshold.csv'), ah, arows)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
