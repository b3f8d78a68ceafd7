#!/usr/bin/python3
"""Rewrite the traces of a sweep folder made by `frictris sweep` with synthetic
data of known laws, and its manifest's run lines with their new sizes and
FNV-1a sums (FORMATS.md section 8), so that `frictris fit --sweep` accepts it.

usage: synth.py DIR [SEED]

The folder's index must list width, height (or @width) and w_c; every trace
keeps its taps.  The data (per point of box L, x = w_c / (0.45 L)):
  rho(t) = rho_inf - drho / (1 + B ln(1 + t/tau)) + a seed's offset + noise
           (F1's law; rho_inf a tanh in ln w_c, F2's law), except
           w_c <= 0.1 L: a quick rise to a plateau reached exactly at t = 60
           (mu = 0 there: A5's plateau), 0.9 <= x < 1.6: plus a wiggle common to every seed
           (F1's chi2/dof > 1),
           the largest box's w_c = inf: rho_inf = 1.03 (F1 beyond 1:
           `unresolved`);
  mu(t)  = mu_0 + c |rho_inf - rho(t)|^beta + noise;
  R(t)   = Janssen's R with chi = 2 x rows, h = 0.8 H, + noise, R = 0 exactly
           for x > 2.2 and w_c = inf (F7's threshold);
  phi(t) = 0.3 + noise, 0 for the largest finite w_c, whose rho and mu are
           then those of w_c = inf seed for seed (D: a duplicate);
  N      = 0.8 H L; mu_pile = mu.
"""

import csv
import math
import os
import sys

import numpy as np

FNV_OFF = 0xcbf29ce484222325
FNV_PRIME = 0x100000001b3


def fnv1a(data):
    h = FNV_OFF
    for b in data:
        h ^= b
        h = (h * FNV_PRIME) & 0xffffffffffffffff
    return h


def g(v):
    return '%.17g' % v


def main(argv):
    d = argv[0]
    seed0 = int(argv[1]) if len(argv) > 1 else 12345
    with open(os.path.join(d, 'index.csv'), newline='') as f:
        rows = list(csv.reader(f))
    hdr = rows[0]
    iw, ih, iwc, isd, itr = (hdr.index('width'), hdr.index('height'), hdr.index('w_c'),
                             hdr.index('seed'), hdr.index('trace'))
    runs = rows[1:]
    widths = sorted({int(r[iw]) for r in runs})
    Lmax = max(widths)
    # the largest finite w_c of each box: the duplicate
    big = {}
    for r in runs:
        if r[iwc] != 'inf':
            L = int(r[iw])
            big[L] = max(big.get(L, 0.0), float(r[iwc]))
    # the inf traces first (the duplicates copy them)
    order = sorted(runs, key=lambda r: 0 if r[iwc] == 'inf' else 1)
    inf_data = {}
    sums = {}
    for r in order:
        L, H = int(r[iw]), int(r[ih])
        wc = math.inf if r[iwc] == 'inf' else float(r[iwc])
        sd = int(r[isd])
        path = os.path.join(d, r[itr])
        with open(path) as f:
            header = f.readline().rstrip('\n')
            T = sum(1 for _ in f) - 1
        cols = header.split(',')
        rs = np.random.default_rng([seed0, L, sd, 0 if wc == math.inf else int(wc * 1000)])
        t = np.arange(T + 1, dtype=float)
        wstar = 0.45 * L
        x = wc / wstar
        lw = math.log(wc) if math.isfinite(wc) else math.log(wstar) + 50
        rho_inf = 0.80 + 0.07 * math.tanh((lw - math.log(wstar)) / 1.0)
        if wc == math.inf and L == Lmax:
            rho_inf = 1.03
        dup = math.isfinite(wc) and wc == big[L]
        if dup and (L, sd) in inf_data:
            rho, mu = inf_data[(L, sd)]
        elif math.isfinite(wc) and wc <= 0.1 * L:
            # a quick rise to a plateau reached exactly at t = 60 (A5: drift 0)
            plateau = 0.74 + 0.01 * rs.standard_normal()
            rho = plateau - 0.05 * np.exp(-t / (3.0 + rs.random()))
            rho[60:] = plateau
            mu = 3.0 * np.abs(plateau - rho) ** 1.5
        else:
            drho = 0.12 + 0.01 * rs.standard_normal()
            B = 0.6 * math.exp(0.05 * rs.standard_normal())
            tau = 4.0 * math.exp(0.05 * rs.standard_normal())
            ri = rho_inf + 0.004 * rs.standard_normal()
            rho = ri - drho / (1 + B * np.log1p(t / tau)) + 0.002 * rs.standard_normal(T + 1)
            if 0.9 <= x < 1.6:
                # a wiggle common to every seed: F1's chi2/dof > 1 (Birge)
                rho = rho + 0.006 * np.sin(2.0 * np.log1p(t))
            mu = 0.01 + 3.0 * np.abs(ri - rho) ** 1.5 + 0.001 * rs.standard_normal(T + 1)
        rho = np.clip(rho, 0.0, 1.0)
        mu = np.clip(np.abs(mu), 0.0, 1.0)
        if wc == math.inf:
            inf_data[(L, sd)] = (rho, mu)
        h = 0.8 * H
        if math.isfinite(wc) and x <= 2.2:
            chi = 2.0 * x
            z = h / chi
            R0 = 1.0 - (-math.expm1(-z)) / z
            R = np.clip(R0 * (1 + 0.05 * rs.standard_normal(T + 1)), 0.0, 1.0)
        else:
            R = np.zeros(T + 1)
        if dup:
            phi = np.zeros(T + 1)
        else:
            phi = np.clip(0.3 + 0.01 * rs.standard_normal(T + 1), 0.0, 1.0)
        N = int(round(0.8 * H * L))
        out = [','.join(cols)]
        for k in range(T + 1):
            line = []
            for c in cols:
                if c == 't':
                    line.append(str(k))
                elif c == 'rho':
                    line.append(g(rho[k]))
                elif c in ('mu', 'mu_pile'):
                    line.append(g(mu[k]))
                elif c == 'R':
                    line.append(g(R[k]))
                elif c == 'phi':
                    line.append(g(phi[k]))
                elif c == 'N':
                    line.append(str(N))
            out.append(','.join(line))
        data = ('\n'.join(out) + '\n').encode()
        with open(path, 'wb') as f:
            f.write(data)
        name = os.path.basename(r[itr])[:-len('.csv')]
        sums[name] = (len(data), fnv1a(data))
    man = os.path.join(d, 'manifest')
    lines = open(man).read().split('\n')
    new = []
    for line in lines:
        if line.startswith('run '):
            parts = line.split(' ')
            name = parts[1]
            if name in sums:
                parts[3] = str(sums[name][0])
                parts[4] = '%016x' % sums[name][1]
            line = ' '.join(parts)
        new.append(line)
    with open(man, 'w') as f:
        f.write('\n'.join(new))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
