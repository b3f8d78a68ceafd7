#!/usr/bin/python3
"""Synthetic sweep folders with known answers for `frictris fit --sweep`.

Not frictris's model: a simple stochastic model (README.md in this folder)
whose parameters are the truths of the analyses of spec/ANALYSIS.md 2.0.0:
rho_inf of every point, w_c* per box, F3's slope, the rise per box, F4's
chi_0 in units of H, and F5/F6's beta.

Each box L = H is one sweep folder, as `frictris paper` makes them
(FORMATS.md section 8: sweep file keys `width = L`, `height = @width`,
`w_c = ...`, `taps = T`, `seeds = S`, base scene `engine = fast`,
`record = rho,mu,R,phi,N,mu_pile`): index.csv, manifest (with the FNV-1a
sums of the index and of every trace) and runs/NAME.csv, byte for byte in
the form `frictris sweep` writes them. Analyse the folders together:
`frictris fit --sweep DIR/L20 --sweep DIR/L40 --sweep DIR/L60 --out OUT`.

Usage (Debian's python with numpy):
  /usr/bin/python3 synth.py DIR [--seed K] [--boxes 20,40,60] [--taps T]
                                [--seeds S] [--duplicate-case]
writes the folders and DIR/truth.json, and prints the folders.
"""

import json
import math
import os
import sys

import numpy as np

# the paper's grid (ANALYSIS.md, "The reproduction"): w_c = round(L f), and inf
FRACTIONS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1, 1.5, 3)

# the model's parameters: the truths
PARAMS = {
    "wc_star_over_L": 0.45,  # w_c* = 0.45 L (F2, F3's slope)
    "a": 0.80,               # plateau rho_p = a + b tanh(ln(w_c/w_c*)/s) (F2)
    "b": 0.06,
    "s": 0.5,
    "sd_seed_ref": 0.008,    # sd of a seed's plateau at L = 20; scales as 1/L
    "sd_tap_ref": 0.004,     # sd of a tap's rho noise at L = 20; scales as 1/L
    "drho": 0.08,            # initial deficit of rho below the plateau
    "tau": 30.0,             # relaxation time (taps), well below T
    "mu_0": 0.05,            # mu = mu_0 + c (deficit)^beta + noise (F5, F6)
    "c": 30.0,
    "beta": 2.0,
    "sd_mu_ref": 0.01,       # sd of a tap's mu noise at L = 20; scales as 1/L
    "mu_pile_factor": 0.5,   # mu_pile = 0.5 mu (beta unchanged)
    "chi0_H": 0.8,           # Janssen: chi = chi_0 H x, x = w_c/w_c* (F4, unit H)
    "h_over_H": 0.7,         # a seed's pile height h = 0.7 H (1 + N(0, sd_h))
    "sd_h": 0.01,
    "sd_R_seed": 0.01,       # a seed's R = Janssen + N(0, sd_R_seed)
    "sd_R_tap": 0.005,       # + a tap's N(0, sd_R_tap)
}

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3

BASE_SCENE = [
    "width = 40", "height = 40", "w_c = 12", "p_up = 0.5", "q = 0.5", "seed = 1",
    "taps = 1000", "init = rain", "max_grains = none", "schedule = tap",
    "record = rho,mu,R,phi,N,mu_pile", "engine = fast",
]


def lround(x):
    return int(math.floor(x + 0.5))


def wc_grid(L, fractions=FRACTIONS):
    """The box's finite w_c: round(L f), each once, at least 1 (cmd_paper.c)."""
    out = []
    for f in fractions:
        w = max(1, lround(L * f))
        if not out or out[-1] != w:
            out.append(w)
    return out


def fnv1a_many(blobs):
    """64-bit FNV-1a of every bytes object, vectorised across the objects."""
    n = len(blobs)
    lens = np.array([len(b) for b in blobs], dtype=np.int64)
    order = np.argsort(-lens, kind="stable")
    maxlen = int(lens.max()) if n else 0
    mat = np.zeros((maxlen, n), dtype=np.uint8)  # mat[i]: byte i of every blob
    for j, k in enumerate(order):
        mat[: lens[k], j] = np.frombuffer(blobs[k], dtype=np.uint8)
    sorted_lens = [int(x) for x in lens[order]]
    h = np.full(n, FNV_OFFSET, dtype=np.uint64)
    prime = np.uint64(FNV_PRIME)
    with np.errstate(over="ignore"):
        common = sorted_lens[-1] if n else 0
        for row in mat[:common]:  # every blob
            h ^= row
            h *= prime
        m = n
        for i in range(common, maxlen):  # the longer blobs, a prefix of order
            while sorted_lens[m - 1] <= i:
                m -= 1
            hv = h[:m]
            hv ^= mat[i, :m]
            hv *= prime
    out = [0] * n
    for j, k in enumerate(order):
        out[k] = int(h[j])
    return out


def windows_of(T):
    """A1's windows of t = 1..T: an index per t (t = 0: -1) and the mean t of
    each window (t in [10^(k/10), 10^((k+1)/10)))."""
    t = np.arange(T + 1)
    k = np.full(T + 1, -1, dtype=np.int64)
    tt = t[1:].astype(float)
    kk = np.floor(10.0 * np.log10(tt)).astype(np.int64)
    # exact boundaries (integers t = 10^(k/10) occur at k = 0, 10, 20, ...)
    kk = np.where(10.0 ** ((kk + 1) / 10.0) <= tt, kk + 1, kk)
    kk = np.where(10.0 ** (kk / 10.0) > tt, kk - 1, kk)
    k[1:] = kk
    tmean = np.zeros(T + 1)
    tmean[0] = 0.0
    for w in np.unique(kk):
        sel = k == w
        tmean[sel] = t[sel].mean()
    return tmean


def janssen(chi, h):
    u = h / chi
    return 1.0 - (1.0 - math.exp(-u)) / u


def plateau(L, wc, p=PARAMS):
    """A point's population plateau (the truth of its rho_inf)."""
    if wc == "inf":
        return p["a"] + p["b"]
    wcs = p["wc_star_over_L"] * L
    return p["a"] + p["b"] * math.tanh(math.log(wc / wcs) / p["s"])


def fmt_trace(t, rho, mu, R, phi, N, mu_pile):
    """The trace CSV (FORMATS.md section 3), as frictris prints it."""
    lines = ["t,rho,mu,R,phi,N,mu_pile"]
    f = "%d,%.17g,%.17g,%.17g,%.17g,%d,%.17g"
    lines.extend(
        f % row for row in zip(t.tolist(), rho.tolist(), mu.tolist(), R.tolist(),
                               phi.tolist(), N.tolist(), mu_pile.tolist()))
    return ("\n".join(lines) + "\n").encode("ascii")


def run_name(L, wc, T, seed):
    return "width=%d_height=%d_w_c=%s_taps=%d_seed=%d" % (L, L, wc, T, seed)


def write_folder(folder, L, wcs, T, S, traces):
    """A sweep folder of box L: traces[(wc, r)] the bytes of replicate r
    (seed r + 1) of w_c = wc (an int or "inf"); the w_c in the sweep's order."""
    os.makedirs(os.path.join(folder, "runs"))
    idx = ["run,width,height,w_c,taps,seed,trace"]
    names, blobs = [], []
    i = 0
    for wc in wcs:
        for r in range(S):
            name = run_name(L, wc, T, r + 1)
            idx.append("%d,%d,%d,%s,%d,%d,runs/%s.csv" % (i, L, L, wc, T, r + 1, name))
            names.append(name)
            blobs.append(traces[(wc, r)])
            i += 1
    index = ("\n".join(idx) + "\n").encode("ascii")
    sums = fnv1a_many([index] + blobs)
    for name, blob in zip(names, blobs):
        with open(os.path.join(folder, "runs", name + ".csv"), "wb") as fh:
            fh.write(blob)
    with open(os.path.join(folder, "index.csv"), "wb") as fh:
        fh.write(index)
    man = ["frictris sweep manifest 1", "sweep seed = 1", "sweep seeds = %d" % S,
           "sweep maps = no", "sweep width = %d" % L, "sweep height = @width",
           "sweep w_c = " + " ".join(str(w) for w in wcs), "sweep taps = %d" % T]
    man += ["scene " + s for s in BASE_SCENE]
    man.append("index %d %016x" % (len(index), sums[0]))
    for name, blob, h in zip(names, blobs, sums[1:]):
        man.append("run %s trace %d %016x" % (name, len(blob), h))
    with open(os.path.join(folder, "manifest"), "wb") as fh:
        fh.write(("\n".join(man) + "\n").encode("ascii"))


def seed_trace(rng, L, wc, T, tmean, p=PARAMS):
    """One seed's trace columns of box L = H at w_c (int or "inf")."""
    scale = 20.0 / L
    finite = wc != "inf"
    rho_p = plateau(L, wc, p) + rng.normal(0.0, p["sd_seed_ref"] * scale)
    deficit = p["drho"] * np.exp(-tmean / p["tau"])  # constant within a window
    t = np.arange(T + 1)
    rho = np.clip(rho_p - deficit + rng.normal(0.0, p["sd_tap_ref"] * scale, T + 1), 0.0, 1.0)
    mu = p["mu_0"] + p["c"] * deficit ** p["beta"] + rng.normal(0.0, p["sd_mu_ref"] * scale, T + 1)
    mu = np.clip(mu, 0.0, 1.0)
    mu[0] = 0.0  # R12: mu(0) = 0
    mu_pile = p["mu_pile_factor"] * mu
    h = p["h_over_H"] * L * (1.0 + rng.normal(0.0, p["sd_h"]))
    Ngr = max(1, lround(h * rho_p * L))  # the grains that fill h rows at rho_p
    N = np.full(T + 1, Ngr, dtype=np.int64)
    if finite:
        x = wc / (p["wc_star_over_L"] * L)
        hs = Ngr / (rho_p * L)  # F7's h of this seed
        R_s = janssen(p["chi0_H"] * L * x, hs) + rng.normal(0.0, p["sd_R_seed"])
        R = np.clip(R_s + rng.normal(0.0, p["sd_R_tap"], T + 1), 0.0, 1.0)
        phi = np.clip(0.6 * math.exp(-x) + 0.02 + rng.normal(0.0, 0.005, T + 1), 1e-4, 1.0)
    else:
        R = np.zeros(T + 1)
        phi = np.zeros(T + 1)
    return t, rho, mu, R, phi, N, mu_pile


def truth_of(boxes, p=PARAMS, fractions=FRACTIONS):
    tr = {"slope": p["wc_star_over_L"], "chi0_H": p["chi0_H"], "beta": p["beta"],
          "boxes": {}, "points": {}}
    for L in boxes:
        wcs = wc_grid(L, fractions)
        tr["boxes"][str(L)] = {
            "wc_star": p["wc_star_over_L"] * L,
            "rise": plateau(L, "inf", p) / plateau(L, wcs[0], p) - 1.0,
        }
        for wc in wcs + ["inf"]:
            tr["points"]["%d/%s" % (L, wc)] = plateau(L, wc, p)
    return tr


def make_sweep(root, seed, boxes=(20, 40, 60), taps=1000, seeds=5, p=PARAMS,
               fractions=FRACTIONS):
    """Write root/L{L} for every box; return (folders, truth)."""
    rng = np.random.default_rng(seed)
    tmean = windows_of(taps)
    folders = []
    for L in boxes:
        wcs = wc_grid(L, fractions) + ["inf"]
        traces = {}
        for wc in wcs:
            for r in range(seeds):
                traces[(wc, r)] = fmt_trace(*seed_trace(rng, L, wc, taps, tmean, p))
        folder = os.path.join(root, "L%d" % L)
        write_folder(folder, L, wcs, taps, seeds, traces)
        folders.append(folder)
    return folders, truth_of(boxes, p, fractions)


def make_duplicate_case(root, seed=7, L=24, taps=200, seeds=3, p=PARAMS):
    """Spec D's exact case, one box L: w_c = inf and four copies of its runs.
    Returns (folder, {w_c: expected duplicate}).
      w_c = 12: every seed's trace the inf run's, phi = R = 0: duplicate 1;
      w_c = 6: the same, but phi = 0.001 at one tap of one seed: 0;
      w_c = 18: phi = 0, but one mu of one seed differs by one ulp: 0;
      w_c = 24: phi = 0, the seeds' traces in another order: 0."""
    rng = np.random.default_rng(seed)
    tmean = windows_of(taps)
    cols = [seed_trace(rng, L, "inf", taps, tmean, p) for _ in range(seeds)]
    traces = {}
    for r in range(seeds):
        traces[("inf", r)] = fmt_trace(*cols[r])
        traces[(12, r)] = fmt_trace(*cols[r])
        t, rho, mu, R, phi, N, mp = cols[r]
        phi6 = phi.copy()
        if r == seeds - 1:
            phi6[taps // 2] = 0.001
        traces[(6, r)] = fmt_trace(t, rho, mu, R, phi6, N, mp)
        mu18 = mu.copy()
        if r == 1:
            mu18[taps // 3] = np.nextafter(mu18[taps // 3], 1.0)
        traces[(18, r)] = fmt_trace(t, rho, mu18, R, phi, N, mp)
        traces[(24, r)] = fmt_trace(*cols[(r + 1) % seeds])
    wcs = [6, 12, 18, 24, "inf"]
    folder = os.path.join(root, "dup")
    write_folder(folder, L, wcs, taps, seeds, traces)
    return folder, {"6": 0, "12": 1, "18": 0, "24": 0, "inf": 0}


def main(argv):
    args = argv[1:]
    if not args or args[0].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    root = args[0]
    opts = {"--seed": "1", "--boxes": "20,40,60", "--taps": "1000", "--seeds": "5"}
    dup = False
    i = 1
    while i < len(args):
        if args[i] == "--duplicate-case":
            dup = True
            i += 1
        elif args[i] in opts and i + 1 < len(args):
            opts[args[i]] = args[i + 1]
            i += 2
        else:
            sys.stderr.write("synth.py: unknown argument %s\n" % args[i])
            return 2
    os.makedirs(root, exist_ok=True)
    boxes = [int(b) for b in opts["--boxes"].split(",")]
    folders, truth = make_sweep(root, int(opts["--seed"]), boxes, int(opts["--taps"]),
                                int(opts["--seeds"]))
    truth["params"] = PARAMS
    if dup:
        folder, expect = make_duplicate_case(root)
        truth["duplicate_case"] = {"folder": folder, "expected": expect}
        folders.append(folder)
    with open(os.path.join(root, "truth.json"), "w") as fh:
        json.dump(truth, fh, indent=1, sort_keys=True)
    print(" ".join(folders))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
