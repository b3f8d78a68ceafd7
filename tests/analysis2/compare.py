#!/usr/bin/python3
"""Compare two `frictris fit --sweep` output folders table by table.

usage: compare.py C_OUT PY_OUT [--verbose] [--lenient-laws]

Rows are matched by `point` (points.csv, walls.csv, laws.csv), by (width,
height) (thresholds.csv, walls_at_threshold.csv) or by key (summary.txt).
A row or a column in one folder and not in the other, a value measured in one
and empty in the other, or a difference beyond the column's tolerance is a
violation: it is printed (table, row, column, both values) and the exit status
is 1.  One line per table gives the largest deviation found per column
(relative: |a - b| / max(|a|, |b|), or absolute where both are near 0).

Tolerances (tol = the largest |a - b| accepted) and why:

  EXACT    categorical and counted columns (keys, n_seeds, n_taps,
           rho_inf_rule, saturated, duplicate, points, F3_boxes, F4_points,
           F4_floored, F4_weighted, F7_points, seeds_compared, f8_better,
           f1_better, neither, the summary's counts): the same decision on
           the same data; any difference is a different reading of the spec.
  MEAN     1e-12 relative (1e-15 absolute): A2's late means and errors,
           rho_inf of a `plateau` point, h, N-based
           values: sums of the same binary64 numbers, in a possibly different
           order (a few ulps).
  DRIFT    1e-13 absolute (or 1e-12 relative): A5's drift and its error,
           m2 - m1 of two means of ~T/4 densities near 1 each: the sums'
           rounding (T/4 x 1e-16) does not cancel in the difference.
  PARAM    max(1e-5 relative, 1e-2 x the parameter's own fit error, when the
           table gives one): fitted parameters.  Two optimisers (GSL's
           trust region and MINPACK's LM) stop at different points of the
           minimum's basin: where the minimum is well determined they agree
           to ~1e-6; where it is flat (an error comparable to the value) they
           may stop anywhere inside a small fraction of the error, which says
           nothing about either implementation.
  DERIVED  1e-5 relative: numbers computed from fitted parameters (x =
           w_c / w_c*, the box's w_c* copied into points.csv, walls at w_c*,
           x_zero, R by Janssen with chi_0 = 1 at x).
  CHI2     1e-5 relative: chi2 and chi2/dof at the optimum, the median dAIC:
           stationary at the minimum, so they agree more closely than the
           parameters (F3's and F7's chi2/dof and F7_birge: DERIVED, their
           data being fitted w_c* and x = w_c / w_c*).
  FITERR   1e-3 relative: the parameters' errors (from the Jacobian at the
           optimum: J moves with where the optimiser stopped).
  REPORTED 1e-3 relative: the reported errors (A6: max of the bootstrap
           error and the Birge-scaled fit error).
  PULL     1e-3 absolute + 1e-3 relative: f2_pull, f3_pull (a residual over
           an error: the residual moves with the fitted law).
  LAWFIT   1e-4 relative: R_F4, R_F7 (the walls by F4's and F7's chi_0).
  BOOT     1e-4 relative (1e-12 absolute): the bootstrap's 16/50/84%
           quantiles.  Every resample is the same picks (GSL's MT19937 and
           uniform_int reproduced), so each resample's value agrees like a
           PARAM, and a quantile interpolates between the same two sorted
           values; a count (`*_boot_n`) is EXACT: a fit that converges on a
           resample in one implementation and not the other is reported
           as a violation, not hidden.
  INTERCEPT 1e-4 x max(|value|, 1): F3's intercept and its bootstrap
           quantiles.  It is a difference of fitted w_c* (of order 1 to
           100 in load units) and can lie near 0, where a relative tolerance
           would demand of it a precision its data (PARAM-close w_c*) lack.
  TEXT     not compared: `f1_note`, `note` (free text).

--lenient-laws: laws.csv's per-seed columns (seeds_compared, f8_better,
f1_better, neither, median_dAIC) are reported as notes, not violations.  For
simulated small boxes a seed's windows are often a staircase of a few grain
counts, which both laws fit best in a limit at infinity (B, tau -> inf; b ->
inf): whether such a fit "converges", and its RSS (0, 1e-30, ...), is the
optimiser's stopping rule, not the data's (README, spec question on F8 (b)).
"""

import csv
import math
import sys

EXACT, MEAN, PARAM, DERIVED, CHI2, FITERR, REPORTED, PULL, LAWFIT, BOOT, TEXT, DRIFT, \
    INTERCEPT = range(13)
NAMES = ['EXACT', 'MEAN', 'PARAM', 'DERIVED', 'CHI2', 'FITERR', 'REPORTED', 'PULL', 'LAWFIT',
         'BOOT', 'TEXT', 'DRIFT', 'INTERCEPT']

POINTS = {
    'n_seeds': EXACT, 'n_taps': EXACT, 'rho_inf': PARAM, 'rho_inf_err': REPORTED,
    'rho_inf_reported_err': REPORTED,
    'rho_inf_rule': EXACT, 'saturated': EXACT, 'drift': DRIFT, 'drift_err': DRIFT,
    'duplicate': EXACT, 'f1_rho_inf': PARAM, 'f1_rho_inf_err': FITERR, 'drho': PARAM,
    'drho_err': FITERR, 'B': PARAM, 'B_err': FITERR, 'tau': PARAM, 'tau_err': FITERR,
    'f1_chi2_dof': CHI2, 'rho_late': MEAN, 'rho_late_err': MEAN, 'R_late': MEAN,
    'R_late_err': MEAN, 'phi_late': MEAN, 'phi_late_err': MEAN, 'mu_late': MEAN,
    'mu_late_err': MEAN, 'mu_0': PARAM, 'mu_0_err': FITERR, 'c': PARAM, 'c_err': FITERR,
    'beta': PARAM, 'beta_err': FITERR, 'wc_star': DERIVED, 'x': DERIVED, 'f2_pull': PULL,
    'rho_inf_boot_median': BOOT, 'rho_inf_boot_lo': BOOT, 'rho_inf_boot_hi': BOOT,
    'rho_inf_boot_n': EXACT, 'f1_note': TEXT,
}
POINTS_ERR = {'rho_inf': 'f1_rho_inf_err', 'f1_rho_inf': 'f1_rho_inf_err', 'drho': 'drho_err',
              'B': 'B_err', 'tau': 'tau_err', 'mu_0': 'mu_0_err', 'c': 'c_err',
              'beta': 'beta_err'}

THRESH = {
    'width': EXACT, 'height': EXACT, 'points': EXACT, 'a': PARAM, 'a_err': FITERR, 'b': PARAM,
    'b_err': FITERR, 'wc_star': PARAM, 'wc_star_fit_err': FITERR, 's': PARAM, 's_err': FITERR,
    'chi2_dof': CHI2, 'wc_star_err': REPORTED, 'wc_star_boot_median': BOOT,
    'wc_star_boot_lo': BOOT, 'wc_star_boot_hi': BOOT, 'wc_star_boot_n': EXACT, 'f3_pull': PULL,
    'rise': PARAM, 'rise_fit_err': FITERR, 'rise_err': REPORTED, 'rise_boot_median': BOOT,
    'rise_boot_lo': BOOT, 'rise_boot_hi': BOOT, 'rise_boot_n': EXACT, 'note': TEXT,
}
THRESH_ERR = {'rise': 'rise_fit_err', 'a': 'a_err', 'b': 'b_err', 'wc_star': 'wc_star_fit_err', 's': 's_err'}

LAWS = {
    'seeds_compared': EXACT, 'f8_better': EXACT, 'f1_better': EXACT, 'neither': EXACT,
    'median_dAIC': CHI2, 'f1_chi2': CHI2, 'f8_chi2': CHI2, 'f8_rho_inf': PARAM,
    'f8_rho_inf_err': FITERR, 'f8_b': PARAM, 'f8_tau': PARAM,
}
LAWS_ERR = {'f8_rho_inf': 'f8_rho_inf_err'}

WALLS = {
    'width': EXACT, 'height': EXACT, 'w_c': EXACT, 'x': DERIVED, 'R_late': MEAN,
    'R_late_err': MEAN, 'h': MEAN, 'R_janssen_chi0_1': DERIVED, 'R_F4': LAWFIT, 'R_F7': LAWFIT,
    'duplicate': EXACT,
}

WAT = {'width': EXACT, 'height': EXACT, 'wc_star': PARAM, 'R': DERIVED, 'R_err': DERIVED,
       'h': DERIVED, 'R_janssen_chi0_1': DERIVED, 'x_zero': DERIVED}

# Fit groups: (value, error) pairs of one fit, and the columns that come
# from that fit.  When either folder's row reports a parameter of the fit
# with an error larger than its value ("not determined", ANALYSIS.md
# "Fits"; the other folder may then have the fit or not: a fit refused as
# degenerate there), the group's columns are not compared: the optimum
# of an undetermined fit is a point of a flat valley (or a limit at
# infinity) and says nothing about either implementation.  Such skips are
# counted and printed, never silent.
GROUPS = {
    'points.csv': [
        ([('f1_rho_inf', 'f1_rho_inf_err'), ('drho', 'drho_err'), ('B', 'B_err'),
          ('tau', 'tau_err')],
         ['f1_rho_inf', 'f1_rho_inf_err', 'drho', 'drho_err', 'B', 'B_err', 'tau', 'tau_err',
          'f1_chi2_dof']),
        ([('mu_0', 'mu_0_err'), ('c', 'c_err'), ('beta', 'beta_err')],
         ['mu_0', 'mu_0_err', 'c', 'c_err', 'beta', 'beta_err']),
    ],
    'thresholds.csv': [
        ([('a', 'a_err'), ('b', 'b_err'), ('wc_star', 'wc_star_fit_err'), ('s', 's_err')],
         ['a', 'a_err', 'b', 'b_err', 's', 's_err']),
    ],
    'laws.csv': [
        ([('f8_rho_inf', 'f8_rho_inf_err')],
         ['f8_rho_inf', 'f8_rho_inf_err', 'f8_b', 'f8_tau', 'f8_chi2', 'f1_chi2']),
    ],
}


def undetermined(row, pairs):
    """True when the row holds the fit and one of its parameters has an error
    larger than itself (or an error that is not finite)."""
    for v, e in pairs:
        a, b = num(row.get(v, '')), num(row.get(e, ''))
        if isinstance(a, float):
            if not isinstance(b, float) or not math.isfinite(b) or abs(b) > abs(a):
                return True
    return False


LAWS_PER_SEED = {'seeds_compared', 'f8_better', 'f1_better', 'neither', 'median_dAIC'}

SUMMARY_EXACT = {'points', 'boxes_with_wc_star', 'saturated', 'unresolved', 'duplicates',
                 'bootstrap', 'F3_boxes', 'F4_points', 'F4_floored', 'F4_weighted', 'F7_points'}


def summary_class(k):
    if k in SUMMARY_EXACT or k.endswith('_boot_n'):
        return EXACT
    if k.startswith('F3_intercept') and not k.endswith(('_err', '_chi2_dof')):
        return INTERCEPT
    if k.endswith('_boot_median') or k.endswith('_boot_lo') or k.endswith('_boot_hi'):
        return BOOT
    if k.endswith('_fit_err') or k == 'F7_chi0_err':
        return FITERR
    if k.endswith('_chi2_dof') or k == 'F7_birge':
        # F3's and F7's chi2 are linear fits to fitted w_c* (F3) and to x =
        # w_c / w_c*: their data carry the PARAM differences of F2
        return DERIVED if k.startswith(('F3_', 'F7_')) else CHI2
    if k.endswith('_err'):
        return REPORTED
    return PARAM


def tol_of(cls, a, b, err):
    m = max(abs(a), abs(b))
    if cls == MEAN:
        return max(1e-12 * m, 1e-15)
    if cls == DRIFT:
        return max(1e-12 * m, 1e-13)
    if cls == PARAM:
        t = 1e-5 * m
        if err is not None and math.isfinite(err):
            t = max(t, 1e-2 * abs(err))
        return max(t, 1e-300)
    if cls == DERIVED:
        return max(1e-5 * m, 1e-15)
    if cls == CHI2:
        return max(1e-5 * m, 1e-15)
    if cls in (FITERR, REPORTED):
        return max(1e-3 * m, 1e-15)
    if cls == PULL:
        return 1e-3 + 1e-3 * m
    if cls == LAWFIT:
        return max(1e-4 * m, 1e-15)
    if cls == BOOT:
        return max(1e-4 * m, 1e-12)
    if cls == INTERCEPT:
        return 1e-4 * max(m, 1.0)
    return 0.0


def num(s):
    s = s.strip()
    if s == '':
        return None
    try:
        return float(s)
    except ValueError:
        return s


def read_csv(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    return rows[0], [dict(zip(rows[0], r)) for r in rows[1:] if r]


def read_summary(path):
    d = {}
    with open(path) as f:
        for line in f:
            line = line.rstrip('\n')
            if not line:
                continue
            k, _, v = line.partition(' ')
            d[k] = v
    return d


class Cmp:
    def __init__(self, verbose, lenient_laws=False):
        self.lenient_laws = lenient_laws
        self.notes = []
        self.violations = []
        self.skipped = []
        self.verbose = verbose

    def flag(self, name, c, msg):
        if self.lenient_laws and name == 'laws.csv' and c in LAWS_PER_SEED:
            self.notes.append(msg + ' [per seed: lenient]')
        else:
            self.violations.append(msg)

    def table(self, name, rowsA, rowsB, classes, errcols, keyf, extra_cols=()):
        """rowsA/rowsB: dict key -> dict col -> str."""
        maxdev = {}
        for k in rowsA:
            if k not in rowsB:
                self.violations.append('%s: row %s only in the first folder' % (name, k))
        for k in rowsB:
            if k not in rowsA:
                self.violations.append('%s: row %s only in the second folder' % (name, k))
        colsA = set().union(*[set(r) for r in rowsA.values()]) if rowsA else set()
        colsB = set().union(*[set(r) for r in rowsB.values()]) if rowsB else set()
        for c in sorted(colsA ^ colsB):
            self.violations.append('%s: column %s only in the %s folder' %
                                   (name, c, 'first' if c in colsA else 'second'))
        for k in rowsA:
            if k not in rowsB:
                continue
            ra, rb = rowsA[k], rowsB[k]
            skip = set()
            for pairs, cols in GROUPS.get(name, []):
                ua, ub = undetermined(ra, pairs), undetermined(rb, pairs)
                if ua or ub:
                    if True:
                        skip.update(cols)
                        self.skipped.append('%s: row %s: %s (not determined in %s)' % (
                            name, k, pairs[0][0] + '...',
                            'both' if ua and ub else ('the first' if ua else 'the second')))
            for c in ra:
                if c not in rb or c in skip:
                    continue
                cls = classes(c) if callable(classes) else classes.get(c, EXACT)
                if cls == TEXT:
                    continue
                va, vb = num(ra[c]), num(rb[c])
                if name == 'points.csv' and c == 'rho_inf' and ra.get('rho_inf_rule') == 'plateau':
                    cls = MEAN
                if va is None and vb is None:
                    continue
                if va is None or vb is None:
                    self.flag(name, c, '%s: row %s column %s: %r vs %r (measured in one only)'
                                           % (name, k, c, ra[c], rb[c]))
                    maxdev[c] = max(maxdev.get(c, 0), float('inf'))
                    continue
                if isinstance(va, str) or isinstance(vb, str) or cls == EXACT:
                    same = (va == vb) if not (isinstance(va, float) and isinstance(vb, float)) \
                        else (va == vb or (math.isinf(va) and math.isinf(vb) and va == vb))
                    if not same:
                        self.flag(name, c, '%s: row %s column %s: %r vs %r' %
                                               (name, k, c, ra[c], rb[c]))
                        maxdev[c] = float('inf')
                    else:
                        maxdev.setdefault(c, 0.0)
                    continue
                if va == vb:
                    maxdev.setdefault(c, 0.0)
                    continue
                if math.isnan(va) or math.isnan(vb) or math.isinf(va) or math.isinf(vb):
                    self.flag(name, c, '%s: row %s column %s: %r vs %r' %
                                           (name, k, c, ra[c], rb[c]))
                    maxdev[c] = float('inf')
                    continue
                err = None
                ec = errcols.get(c)
                if ec:
                    e = num(ra.get(ec, ''))
                    if isinstance(e, float):
                        err = e
                d = abs(va - vb)
                m = max(abs(va), abs(vb))
                rel = d / m if m > 0 else d
                maxdev[c] = max(maxdev.get(c, 0.0), rel)
                t = tol_of(cls, va, vb, err)
                if d > t:
                    self.flag(name, c, 
                        '%s: row %s column %s: %s vs %s (|diff| %.3g > tol %.3g, %s)' %
                        (name, k, c, ra[c], rb[c], d, t, NAMES[cls]))
        parts = []
        for c in sorted(maxdev, key=lambda c: -maxdev[c]):
            v = maxdev[c]
            if v > 0 or self.verbose:
                parts.append('%s %.2g' % (c, v))
        print('%s: %d rows; largest relative deviation per column: %s' %
              (name, len(rowsA), ', '.join(parts) if parts else 'none (identical)'))


def main(argv):
    verbose = '--verbose' in argv
    lenient = '--lenient-laws' in argv
    argv = [a for a in argv if a not in ('--verbose', '--lenient-laws')]
    if len(argv) != 2:
        print(__doc__.split('\n\n')[1], file=sys.stderr)
        return 2
    A, B = argv
    cmp = Cmp(verbose, lenient)

    def by(path, keyf):
        try:
            _, rows = read_csv(path)
        except FileNotFoundError:
            cmp.violations.append('%s: missing' % path)
            return {}
        return {keyf(r): r for r in rows}

    pointkey = lambda r: r['point']
    boxkey = lambda r: (r.get('width', ''), r.get('height', ''))

    pa, pb = by(A + '/points.csv', pointkey), by(B + '/points.csv', pointkey)
    cls = lambda c: POINTS.get(c, EXACT)  # the key columns: exact
    cmp.table('points.csv', pa, pb, cls, POINTS_ERR, pointkey)
    cmp.table('thresholds.csv', by(A + '/thresholds.csv', boxkey), by(B + '/thresholds.csv', boxkey),
              THRESH, THRESH_ERR, boxkey)
    sa, sb = read_summary(A + '/summary.txt'), read_summary(B + '/summary.txt')
    # summary: one row, the keys as columns
    serr = {}
    for k in sa:
        if k + '_fit_err' in sa:
            serr[k] = k + '_fit_err'
    serr['F7_chi0'] = 'F7_chi0_err'
    cmp.table('summary.txt', {'summary': sa}, {'summary': sb}, summary_class, serr, None)
    cmp.table('laws.csv', by(A + '/laws.csv', pointkey), by(B + '/laws.csv', pointkey), LAWS,
              LAWS_ERR, pointkey)
    cmp.table('walls.csv', by(A + '/walls.csv', pointkey), by(B + '/walls.csv', pointkey), WALLS,
              {}, pointkey)
    cmp.table('walls_at_threshold.csv', by(A + '/walls_at_threshold.csv', boxkey),
              by(B + '/walls_at_threshold.csv', boxkey), WAT, {}, boxkey)
    if cmp.skipped:
        print('%d undetermined fits not compared%s' % (
            len(cmp.skipped), ':' if verbose else ' (--verbose lists them)'))
        if verbose:
            for s in cmp.skipped:
                print('  ' + s)
    if cmp.notes:
        print('%d notes (not violations):' % len(cmp.notes))
        for v in cmp.notes:
            print('  ' + v)
    if cmp.violations:
        print('%d violations:' % len(cmp.violations))
        for v in cmp.violations:
            print('  ' + v)
        return 1
    print('no violation')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
