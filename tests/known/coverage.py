#!/usr/bin/python3
"""Known answers for the statistics of `frictris fit --sweep` (spec/ANALYSIS.md
2.0.0): coverage of their reported errors on synthetic sweeps (synth.py).

Usage (Debian's python with numpy):
  /usr/bin/python3 coverage.py FRICTRIS [--trials 200] [--bootstrap 20]
      [--jobs 2] [--f6-trials 40] [--f6-resamples 50]

Trial k (k = 0 .. trials-1) synthesizes a sweep from seed 1000 + k (boxes
L = H = 20, 40, 60), runs `FRICTRIS fit --sweep DIR/L20 --sweep DIR/L40
--sweep DIR/L60 --bootstrap B --out OUT` and compares every estimate with
the truth of the model: within its reported error, within two. Trials
k < f6-trials also synthesize a small sweep (L = 40, w_c = 8, 60, inf; seed
1000 + k) and run `FRICTRIS fit --sweep DIR --mobility-study R`: F6's 68%
intervals of beta (A4) against beta = 2. First, spec D's exact case
(synth.make_duplicate_case) must give duplicate = 1 exactly where it should.

The rule (spec/ANALYSIS.md A6: every reported error is the half-width of a
one-sigma interval): every judged estimator covers its truth within 1
reported error in at least the nominal 68.27% of the trials that computed it,
less two binomial standard errors of that fraction (6.6% at 200 trials: an
exactly calibrated interval falls below 68.27% in half of all sets of
trials, so a rule without the allowance would fail calibrated estimators at
random), and is unbiased: |mean pull| < 3 sd(pull)/sqrt(n). Within 2 errors
is printed, not judged: the errors claim one sigma, and intervals from 5
seeds have Student's tails (a t with 4 degrees covers 88.4% at +-2
standard errors), which no factor on a one-sigma error can make normal at
both +-1 and +-2. F5's own fit error is printed, not judged: the report's
beta errors are F6's bootstrap (A3), which is judged. Exit status 0 when
every rule holds, 1 when one does not, 2 on usage or a trial's error.
Every estimate's table row is printed whatever the verdict; the z beside a
coverage is (coverage - nominal) / its binomial standard error. F6's choices
F6's other choices and single points' rows are shown, not judged (judged(), below).
"""

import csv
import math
import multiprocessing
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # no __pycache__ in the source folder
sys.path.insert(0, HERE)
import synth  # noqa: E402

NOMINAL1 = math.erf(1 / math.sqrt(2))  # 0.6827
NOMINAL2 = math.erf(2 / math.sqrt(2))  # 0.9545

# rho_inf's chosen points: below, near and far above w_c* = 0.45 L, and inf
RHO_POINTS = ["20/4", "20/8", "20/inf", "40/8", "40/20", "40/inf", "60/12", "60/30", "60/inf"]
BETA_POINTS = ["40/8", "40/20", "40/inf"]
BOXES = (20, 40, 60)
F6_FRACTIONS = (0.2, 1.5)  # L = 40: w_c = 8 and 60, with inf
F6_JUDGED = ["A3", "mu_pile"]
# free-rho_inf is shown, not judged: its rho_inf must exceed every rho it is
# fitted on, so the late windows' noise pushes it (and beta) up (ANALYSIS.md
# F6 offers it as a sensitivity, not an estimate)
# Shown, not judged: rho-bins and raw pair every tap's noisy rho with its mu
# (the noise in the abscissa, and the seeds' plateaus pooled, make their beta
# differ from the model's); t>=100 and t>=300 see a deficit below 0.003
# (tau = 30 taps), whose mobility signal c deficit^2 < 3e-4 is below the
# noise: beta is not determined there, whatever the estimator

FRICTRIS = None
OPTS = {}


def num(s):
    if s is None or s == "" or s.lower() == "nan":
        return None
    v = float(s)
    return v if math.isfinite(v) else None


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def read_summary(path):
    out = {}
    with open(path) as fh:
        for line in fh:
            parts = line.rstrip("\n").split(" ", 1)
            out[parts[0]] = parts[1] if len(parts) > 1 else ""
    return out


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stdout[-3000:]))
    return p.stdout


def birge(fit_err, chi2_dof):
    """A fit's error scaled by max(1, sqrt(chi2/dof)) (A6), or None."""
    e, c = num(fit_err), num(chi2_dof)
    if e is None:
        return None
    return e * max(1.0, math.sqrt(c)) if c is not None else e


def rec(out, name, est, err, truth, lo=None, hi=None, fit_err=None):
    """One estimate: (name, estimate, reported error, truth, boot lo, boot hi,
    the fit's own error scaled by its Birge ratio)."""
    out.append((name, num(est), num(err), truth, num(lo), num(hi),
                fit_err if fit_err is None or isinstance(fit_err, float) else num(fit_err)))


def main_trial(k):
    """Trial k: the sweep of seed 1000 + k, its estimates against the truth."""
    seed = 1000 + k
    tmp = tempfile.mkdtemp(prefix="frictris-known-")
    try:
        folders, truth = synth.make_sweep(os.path.join(tmp, "s"), seed, BOXES)
        outdir = os.path.join(tmp, "out")
        cmd = [FRICTRIS, "fit"]
        for f in folders:
            cmd += ["--sweep", f]
        if OPTS["bootstrap"] > 0:  # 0: the option's default, not given
            cmd += ["--bootstrap", str(OPTS["bootstrap"])]
        cmd += ["--out", outdir]
        run(cmd)
        pts = read_csv(os.path.join(outdir, "points.csv"))
        thr = read_csv(os.path.join(outdir, "thresholds.csv"))
        summ = read_summary(os.path.join(outdir, "summary.txt"))
        out, rules, unsat = [], {}, [0, 0]
        bykey = {}
        for r in pts:
            key = "%s/%s" % (r["width"], r["w_c"])
            bykey[key] = r
            rules[r.get("rho_inf_rule", "?")] = rules.get(r.get("rho_inf_rule", "?"), 0) + 1
            unsat[0] += r.get("saturated") == "0"
            unsat[1] += 1
            t = truth["points"][key]
            fe = r.get("rho_late_err") if r.get("rho_inf_rule") == "plateau" else r.get("f1_rho_inf_err")
            args = (r.get("rho_inf"), r.get("rho_inf_err"), t,
                    r.get("rho_inf_boot_lo"), r.get("rho_inf_boot_hi"), fe)
            rec(out, "rho_inf all points", *args)
            if key in RHO_POINTS:
                rec(out, "rho_inf " + key, *args)
            if key in BETA_POINTS:
                rec(out, "F5 beta " + key, r.get("beta"), r.get("beta_err"), truth["beta"])
        for r in thr:
            L = r["width"]
            tb = truth["boxes"][L]
            rec(out, "w_c* L=" + L, r.get("wc_star"), r.get("wc_star_err"), tb["wc_star"],
                r.get("wc_star_boot_lo"), r.get("wc_star_boot_hi"),
                birge(r.get("wc_star_fit_err"), r.get("chi2_dof")))
            # the rise's w_c_min: the box's smallest finite w_c with a rho_inf
            finite = sorted((int(p["w_c"]) for p in pts
                             if p["width"] == L and p["w_c"] != "inf" and num(p["rho_inf"]) is not None))
            if finite:
                tr = synth.plateau(int(L), "inf") / synth.plateau(int(L), finite[0]) - 1.0
                rec(out, "rise L=" + L, r.get("rise"), r.get("rise_err"), tr,
                    r.get("rise_boot_lo"), r.get("rise_boot_hi"), r.get("rise_fit_err"))
        rec(out, "F3 slope (origin)", summ.get("F3_slope_origin"), summ.get("F3_slope_origin_err"),
            truth["slope"], summ.get("F3_slope_origin_boot_lo"), summ.get("F3_slope_origin_boot_hi"),
            birge(summ.get("F3_slope_origin_fit_err"), summ.get("F3_slope_origin_chi2_dof")))
        rec(out, "F4 chi_0 (unit H)", summ.get("F4_chi0_H"), summ.get("F4_chi0_H_err"),
            truth["chi0_H"], summ.get("F4_chi0_H_boot_lo"), summ.get("F4_chi0_H_boot_hi"),
            birge(summ.get("F4_chi0_H_fit_err"), summ.get("F4_chi0_H_chi2_dof")))
        f6 = f6_trial(k, tmp) if k < OPTS["f6_trials"] else []
        return {"k": k, "seed": seed, "records": out + f6, "rules": rules, "unsat": unsat}
    except Exception as e:  # noqa: BLE001 - every failure is reported with its seed
        return {"k": k, "seed": seed, "error": "%s: %s" % (type(e).__name__, e)}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def f6_trial(k, tmp):
    """F6 on a small sweep (L = 40: w_c = 8, 60, inf) of seed 1000 + k."""
    folders, truth = synth.make_sweep(os.path.join(tmp, "m"), 1000 + k, (40,),
                                      fractions=F6_FRACTIONS)
    outdir = os.path.join(tmp, "mout")
    run([FRICTRIS, "fit", "--sweep", folders[0], "--mobility-study", str(OPTS["f6_resamples"]),
         "--out", outdir])
    out = []
    for r in read_csv(os.path.join(outdir, "mobility-study.csv")):
        med, lo, hi = num(r.get("beta_median")), num(r.get("beta_lo")), num(r.get("beta_hi"))
        err = (hi - lo) / 2 if lo is not None and hi is not None else None
        name = "F6 beta %s" % r["choice"]
        key = "40/%s" % r["w_c"]
        names = [name + " (all points)"]
        if r["choice"] == "A3":
            names.append(name + " " + key)
        for nm in names:
            out.append((nm, med, err, truth["beta"], lo, hi, num(r.get("beta_err"))))
    return out


def duplicate_case():
    """Spec D's exact case: (ok, message)."""
    tmp = tempfile.mkdtemp(prefix="frictris-known-dup-")
    try:
        folder, expect = synth.make_duplicate_case(tmp)
        outdir = os.path.join(tmp, "out")
        run([FRICTRIS, "fit", "--sweep", folder, "--out", outdir])
        pts = read_csv(os.path.join(outdir, "points.csv"))
        if pts and "duplicate" not in pts[0]:
            return False, "points.csv has no column duplicate"
        got = {r["w_c"]: r["duplicate"] for r in pts}
        bad = ["w_c = %s: duplicate = %s, expected %d" % (w, got.get(w), e)
               for w, e in sorted(expect.items()) if got.get(w) != str(e)]
        summ = read_summary(os.path.join(outdir, "summary.txt"))
        if summ.get("duplicates") != "1":
            bad.append("summary.txt: duplicates %s, expected 1" % summ.get("duplicates"))
        return not bad, "; ".join(bad) if bad else "duplicate = 1 exactly at the copy with phi = 0"
    except Exception as e:  # noqa: BLE001
        return False, "%s: %s" % (type(e).__name__, e)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def init_worker(frictris, opts):
    global FRICTRIS, OPTS
    FRICTRIS, OPTS = frictris, opts


def summarise(records):
    """Per estimator: n, within 1 and 2 errors, pulls, bootstrap interval."""
    by = {}
    order = []
    for name, est, err, truth, lo, hi, fe in records:
        if name not in by:
            by[name] = {"n": 0, "missing": 0, "w1": 0, "w2": 0, "pulls": [], "boot": [0, 0],
                        "dev": [], "fit": [0, 0]}
            order.append(name)
        s = by[name]
        if est is None or err is None or not err > 0:
            s["missing"] += 1
            continue
        pull = (est - truth) / err
        s["n"] += 1
        s["w1"] += abs(est - truth) <= err
        s["w2"] += abs(est - truth) <= 2 * err
        s["pulls"].append(pull)
        s["dev"].append(est - truth)
        if lo is not None and hi is not None:
            s["boot"][0] += 1
            s["boot"][1] += lo <= truth <= hi
        if fe is not None and fe > 0:
            s["fit"][0] += 1
            s["fit"][1] += abs(est - truth) <= fe
    return order, by


def judged(name):
    """The estimators the report uses, over every trial and point they
    cover, are judged: rho_inf (every point pooled), w_c* and the rise of
    each box, F3's slope, F4's chi_0, F6's A3 beta (every point pooled; and
    mu_pile, the same law here).  Rows of single points, and F6's other
    choices (sensitivities, not estimates), are shown: with some 30 rows a
    2-standard-error allowance fails about one calibrated row in 40 at
    random, and a single point's row is a diagnosis of the pooled one."""
    if name.startswith("F6 beta"):
        return any(name == "F6 beta %s (all points)" % c for c in F6_JUDGED)
    if name.startswith("rho_inf"):
        return name == "rho_inf all points"
    return not name.startswith("F5 beta")


def table(order, by):
    lines = []
    lines.append("| estimator | n | missing | within 1 err (68.3%; z) | within 2 (95.4%; z; shown) | mean pull "
                 "| sd pull | mean est - truth | boot 16-84% covers | fit err covers | rule |")
    lines.append("|" + "---|" * 11)
    failures = []
    for name in order:
        s = by[name]
        n = s["n"]
        if n == 0:
            lines.append("| %s | 0 | %d | | | | | | | | %s |" % (
                name, s["missing"], "FAIL (never computed)" if judged(name) else "shown"))
            if judged(name):
                failures.append("%s: never computed" % name)
            continue
        f1, f2 = s["w1"] / n, s["w2"] / n
        m = sum(s["pulls"]) / n
        sd = math.sqrt(sum((p - m) ** 2 for p in s["pulls"]) / (n - 1)) if n > 1 else float("nan")
        dev = sum(s["dev"]) / n

        def frac(c):
            return "%.1f%% (%d)" % (100.0 * c[1] / c[0], c[0]) if c[0] else ""
        why = []
        allowance = 2 * math.sqrt(NOMINAL1 * (1 - NOMINAL1) / n)
        if f1 < NOMINAL1 - allowance:
            why.append("1-err coverage")
        if n > 1 and not abs(m) < 3 * sd / math.sqrt(n):
            why.append("biased")
        if not judged(name):
            verdict = "shown" + (" (%s)" % ", ".join(why) if why else "")
        elif why:
            verdict = "FAIL: " + ", ".join(why)
            failures.append("%s: %s" % (name, ", ".join(why)))
        else:
            verdict = "pass"
        z1 = (f1 - NOMINAL1) / math.sqrt(NOMINAL1 * (1 - NOMINAL1) / n)
        z2 = (f2 - NOMINAL2) / math.sqrt(NOMINAL2 * (1 - NOMINAL2) / n)
        lines.append("| %s | %d | %d | %.1f%% (%+.1f) | %.1f%% (%+.1f) | %+.3f | %.3f | %+.3g | %s | %s "
                     "| %s |" % (name, n, s["missing"], 100 * f1, z1, 100 * f2, z2, m, sd, dev,
                                 frac(s["boot"]), frac(s["fit"]), verdict))
    return lines, failures


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    frictris = os.path.abspath(argv[1])
    # B = 20: the whole test's CPU time is about 200 x 3.9 s (synthesis 0.9 s,
    # fit 1.1 s + 0.06 s a resample, F6 1.5 s on a fifth of the trials)
    opts = {"trials": 200, "bootstrap": 20, "jobs": 2, "f6_trials": 40, "f6_resamples": 50}
    i = 2
    while i < len(argv):
        key = argv[i].lstrip("-").replace("-", "_")
        if key not in opts or i + 1 >= len(argv):
            sys.stderr.write("coverage.py: unknown option %s\n%s" % (argv[i], __doc__))
            return 2
        opts[key] = int(argv[i + 1])
        i += 2
    t0 = time.time()
    print("frictris known answers: %s, %d trials (seeds 1000 ..), --bootstrap %d, F6 on %d "
          "trials with %d resamples, %d processes" % (frictris, opts["trials"], opts["bootstrap"],
                                                      min(opts["f6_trials"], opts["trials"]),
                                                      opts["f6_resamples"], opts["jobs"]))
    init_worker(frictris, opts)
    ok_dup, msg = duplicate_case()
    print("spec D, the exact duplicate case: %s: %s" % ("pass" if ok_dup else "FAIL", msg))
    sys.stdout.flush()
    results = []
    with multiprocessing.Pool(opts["jobs"], initializer=init_worker,
                              initargs=(frictris, opts)) as pool:
        for res in pool.imap_unordered(main_trial, range(opts["trials"])):
            results.append(res)
            if "error" in res:
                print("trial %d (seed %d): ERROR: %s" % (res["k"], res["seed"], res["error"]))
                sys.stdout.flush()
            if len(results) % 20 == 0:
                print("  %d/%d trials, %.0f s" % (len(results), opts["trials"], time.time() - t0))
                sys.stdout.flush()
    results.sort(key=lambda r: r["k"])
    errors = [r for r in results if "error" in r]
    records = [x for r in results if "records" in r for x in r["records"]]
    rules = {}
    for r in results:
        for k, v in r.get("rules", {}).items():
            rules[k] = rules.get(k, 0) + v
    order, by = summarise(records)
    groups = ("rho_inf", "w_c*", "rise", "F3", "F4", "F5", "F6")
    order.sort(key=lambda nm: next(i for i, g in enumerate(groups + ("",)) if nm.startswith(g)))
    lines, failures = table(order, by)
    print()
    print("\n".join(lines))
    print()
    print("A5's rules over every point of every trial: " +
          ", ".join("%s %d" % kv for kv in sorted(rules.items())))
    # A5: every synthetic point is stationary after T/2, its d(s) normal, so
    # the one-sided Student test calls it unsaturated 5% of the time exactly
    u0 = sum(r["unsat"][0] for r in results if "unsat" in r)
    u1 = sum(r["unsat"][1] for r in results if "unsat" in r)
    if u1:
        fu, se = u0 / u1, math.sqrt(0.05 * 0.95 / u1)
        ok_sat = abs(fu - 0.05) <= 3 * se
        print("A5's drift test on stationary points: %d of %d called unsaturated, %.2f%% "
              "(spec: 5%%; 3 standard errors: %.2f%%): %s" % (u0, u1, 100 * fu, 300 * se,
                                                             "pass" if ok_sat else "FAIL"))
    else:
        ok_sat = False
    n = max(1, len(results) - len(errors))
    print("binomial standard error of a coverage over %d trials: %.1f%% at 68.3%%, %.1f%% at 95.4%%"
          % (n, 100 * math.sqrt(NOMINAL1 * (1 - NOMINAL1) / n),
             100 * math.sqrt(NOMINAL2 * (1 - NOMINAL2) / n)))
    print("%d trials, %d errors, %.0f s" % (len(results), len(errors), time.time() - t0))
    if errors:
        print("trials that failed (seeds): " + " ".join(str(r["seed"]) for r in errors))
    if not ok_dup:
        failures.insert(0, "spec D's exact case: " + msg)
    if not ok_sat:
        failures.insert(0, "A5's drift test: not 5% unsaturated on stationary points")
    if failures:
        print("FAIL:")
        for f in failures:
            print("  " + f)
    else:
        print("PASS")
    if errors:
        return 2
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
