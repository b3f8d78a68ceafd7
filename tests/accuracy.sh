#!/usr/bin/env bash
# accuracy.sh FRICTRIS OUT [--quick] - statistical accuracy against compute
# (`make accuracy`): how the standard errors of rho_inf (F1) and of w_c*
# (F2) fall with seeds and taps, for L = 40 and L = 100, near w_c* and far
# from it, and F1's bias at short T.  Prints a Markdown report on stdout
# (spec/reports/bench/ keeps one); the sweeps stay in OUT, and a second run
# reuses them (sweeps resume).
#
# Method (spec/ANALYSIS.md, "--seeds", "--taps" and "Planning"): per box two
# sweeps, 10^4 taps, engine = fast.  The box sweep LL: every w_c of the
# paper's grid, 12 seeds (w_c* needs F2 over the whole grid).  The point
# sweep LLpts: only the three w_c of rho_inf's points (near w_c*: round(0.5
# L); below: round(0.2 L); inf), 48 seeds (seed 1 on: its first 12 are the
# box sweep's runs again, the seed rule).  For S seeds and T taps a sweep's
# replicates are cut into S_MAX/S disjoint groups; each group is fitted
# alone (frictris fit --sweep DIR --seeds g*S:S --taps T): w_c* from the
# box sweep (S in 1 2 3 4 6 12), rho_inf from the point sweep (S in 1 2 3 4
# 6 8 12 16 24 48; the one group of 48 for the bias).  The standard deviation of the groups' estimates is the
# standard error that S seeds of T taps achieve (measured, not modelled);
# it is printed beside the median of the fits' own error bars, with the
# number of groups it rests on (its own relative uncertainty is about
# 1/sqrt(2(G-1))).  The bias at T: group g's estimate at T minus the same
# group's at the longest T (10^4), averaged over the groups (paired: the
# seeds' scatter cancels).
#
# The same rows, machine-readable, go to OUT/accuracy.csv (spec/ANALYSIS.md,
# "Planning"; `frictris plan` embeds the committed copy): one row per
# quantity, point, T and S with columns L, quantity (rho_inf or wc_star),
# point (near, below, inf or star), w_c (the point's; empty for w_c*), T, S,
# G, n (the groups whose fit gave a value), sd (their scatter; empty when
# n < 2), fit_error (the median of the fits' own error
# bars; empty if none), estimates (the groups' values, space-separated),
# core_seconds (one run of run_taps taps at L, core-seconds), run_taps,
# bias (the mean over groups of the estimate at T minus the same group's at
# run_taps; empty without a pair), bias_err (its standard error, sd of the
# differences / sqrt(pairs); empty below 2 pairs) and pairs (the groups
# with both estimates).
set -euo pipefail
F=$1
OUT=$2
QUICK=${3:-}
mkdir -p "$OUT/fits"
if [ "$QUICK" = --quick ]; then # a smoke test of the script: meaningless numbers
    boxes="12 16"; smax=4; taps=300; tlist="100 300"; slist="1 2 4"; pmax=4; pslist="1 2 4"
else
    boxes="40 100"; smax=12; taps=10000; tlist="1000 3000 10000"; slist="1 2 3 4 6 12"
    pmax=48; pslist="1 2 3 4 6 8 12 16 24 48"
fi
tfull=${tlist##* } # the longest T: the bias is against it

fracs="0.05 0.1 0.2 0.3 0.4 0.5 0.6 0.8 1 1.5 3"
declare -A run_seconds

# the w_c of a point: near w_c* (0.5 L, w_c* is about 0.45 L), far below
# (0.2 L), the Tetris limit (inf)
near_far() { awk -v L="$1" 'BEGIN { printf "%d %d inf", int(0.5 * L + 0.5), int(0.2 * L + 0.5) }'; }

# run_sweep NAME: runs OUT/NAME.sweep, -j nproc; the time per run, from the
# runs this invocation makes (a resumed sweep makes fewer; one that makes
# none keeps the time recorded before), into OUT/NAME.seconds
run_sweep() {
    local before=0 start end made
    [ -d "$OUT/$1/runs" ] && before=$(find "$OUT/$1/runs" -name '*.csv' | wc -l)
    start=$(date +%s.%N)
    "$F" sweep "$OUT/$1.sweep" -j "$(nproc)" >/dev/null
    end=$(date +%s.%N)
    made=$(($(find "$OUT/$1/runs" -name '*.csv' | wc -l) - before))
    if [ "$made" -gt 0 ]; then
        awk -v a="$start" -v b="$end" -v n="$made" -v j="$(nproc)" 'BEGIN { printf "%.3f\n", (b - a) * j / n }' >"$OUT/$1.seconds"
    fi
}

CSV="$OUT/accuracy.csv"
echo "L,quantity,point,w_c,T,S,G,n,sd,fit_error,estimates,core_seconds,run_taps,bias,bias_err,pairs" >"$CSV.tmp"
for L in $boxes; do
    wcs=""
    for f in $fracs; do wcs="$wcs $(awk -v L="$L" -v f="$f" 'BEGIN { v = int(L * f + 0.5); if (v < 1) v = 1; print v }')"; done
    wcs=$(echo "$wcs inf" | tr ' ' '\n' | awk 'NF && !seen[$0]++' | tr '\n' ' ')
    cat >"$OUT/L$L.sweep" <<EOF
# accuracy against compute: box L = H = $L, the paper's w_c grid
out = L$L
width = $L
height = @width
w_c = $wcs
taps = $taps
seeds = $smax
engine = fast
EOF
    cat >"$OUT/L${L}pts.sweep" <<EOF
# accuracy against compute: box L = H = $L, the planner's rho_inf points, $pmax seeds
out = L${L}pts
width = $L
height = @width
w_c = $(near_far "$L")
taps = $taps
seeds = $pmax
engine = fast
EOF
    run_sweep "L$L"
    run_sweep "L${L}pts"
    # the cost of a run: the box sweep's timing (the point sweep's if it has none)
    run_seconds[$L]=$(cat "$OUT/L$L.seconds" 2>/dev/null || cat "$OUT/L${L}pts.seconds" 2>/dev/null || echo nan)
done

# fit_group SWEEP S T G: fits replicates G*S .. G*S+S-1 of OUT/SWEEP, first T taps
fit_group() {
    local d="$OUT/fits/$1-S$2-T$3-G$4"
    if [ ! -f "$d/thresholds.csv" ]; then
        "$F" fit --sweep "$OUT/$1" --seeds "$(($4 * $2)):$2" --taps "$3" --out "$d" >/dev/null 2>"$d.log" ||
            { echo "fit failed: $d (see $d.log)" >&2; exit 1; }
    fi
    echo "$d"
}

# column_of FILE KEY VALUE A B: "A,B" of the first row of the CSV table FILE
# whose column KEY is VALUE (KEY empty: the first row), columns found by
# name; "nan,nan" if there is none
column_of() {
    awk -F, -v key="$2" -v val="$3" -v a="$4" -v b="$5" '
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        key == "" || $c[key] == val { print $c[a] "," $c[b]; found = 1; exit }
        END { if (!found) print "nan,nan" }' "$1"
}

# group_values SWEEP WC S T: "value,error" of each of the S_MAX/S groups, in
# group order (w_c* when WC is star, else rho_inf of the point w_c = WC)
group_values() {
    local max=$smax vals="" g d
    [ "$2" = star ] || max=$pmax
    for ((g = 0; g < max / $3; g++)); do
        d=$(fit_group "$1" "$3" "$4" "$g")
        if [ "$2" = star ]; then
            vals="$vals $(column_of "$d/thresholds.csv" '' '' wc_star wc_star_err)"
        else
            vals="$vals $(column_of "$d/points.csv" w_c "$2" rho_inf rho_inf_err)"
        fi
    done
    echo "$vals"
}

echo "# Statistical accuracy against compute"
echo
echo "frictris $("$F" --version | awk '{print $2}'), $(date -u '+%Y-%m-%d'), engine = fast, on this machine ($(nproc) cores)."
echo "Method: tests/accuracy.sh. rho_inf: a sweep of $pmax seeds x $taps taps at its three points (near w_c*,"
echo "w_c = round(0.5 L); below, round(0.2 L); inf); w_c* (F2): a sweep of $smax seeds x $taps taps per w_c of"
echo "the paper's grid. For S seeds and T taps the replicates are cut into S_MAX/S disjoint groups, each"
echo "fitted alone; SD = the scatter of the groups' estimates, the measured standard error; fit = the median"
echo "of the fits' own error bars; G = groups; bias = the mean over the groups of (the group's estimate at"
echo "T) - (the same group's at $tfull taps), +- its standard error (paired: the seeds' scatter cancels)."
echo "An SD over G groups is itself uncertain by a factor of about 1 +- 1/sqrt(2(G-1)): +-71% at G = 2,"
echo "+-41% at G = 4, +-21% at G = 12, +-10% at G = 48. A fit's error bar can be far off (F1 on one noisy"
echo "trace can leave a parameter undetermined): the SD is the measurement, the median fit error a comparison."
echo
for L in $boxes; do
    read -r near below tetris <<<"$(near_far "$L")"
    echo "## L = H = $L (one run of $taps taps: ${run_seconds[$L]} s of one core)"
    echo
    echo "| quantity | T taps | S seeds | G | SD over groups | mean fit error | bias vs $tfull taps |"
    echo "|---|---|---|---|---|---|---|"
    for item in "$near:near:rho_inf at w_c = $near (near w_c*)" "$below:below:rho_inf at w_c = $below (below w_c*)" \
                "$tetris:inf:rho_inf at w_c = inf" "star:star:w_c* (F2)"; do
        wc=${item%%:*}
        rest=${item#*:}
        point=${rest%%:*}
        what=${rest#*:}
        if [ "$point" = star ]; then sweep="L$L"; max=$smax; ss=$slist; else sweep="L${L}pts"; max=$pmax; ss=$pslist; fi
        for T in $tlist; do
            for S in $ss; do
                G=$((max / S))
                vals=$(group_values "$sweep" "$wc" "$S" "$T")
                fulls=$(group_values "$sweep" "$wc" "$S" "$tfull")
                awk -v vals="$vals" -v fulls="$fulls" -v q="$what" -v T="$T" -v S="$S" -v G="$G" \
                    -v csv="$CSV.tmp" -v L="$L" -v point="$point" -v wc="$wc" -v per="${run_seconds[$L]}" -v full="$taps" '
                    function ok(x) { return x != "nan" && x != "" }
                    BEGIN {
                        ng = split(vals, V, " "); split(fulls, W, " ")
                        for (g = 1; g <= ng; g++) {
                            split(V[g], a, ","); split(W[g], b, ",")
                            if (!ok(a[1])) continue
                            n++; s += a[1]; ss += a[1] * a[1]; est = est (n > 1 ? " " : "") a[1]
                            if (ok(a[2])) e[++ne] = a[2] + 0
                            if (ok(b[1])) { d = a[1] - b[1]; np++; ds += d; dss += d * d }
                        }
                        sd = (n > 1) ? sqrt((ss - s * s / n) / (n - 1)) : -1
                        for (i = 2; i <= ne; i++) { v = e[i]; for (j = i - 1; j >= 1 && e[j] > v; j--) e[j + 1] = e[j]; e[j + 1] = v }
                        med = ne == 0 ? -1 : (ne % 2 ? e[(ne + 1) / 2] : (e[ne / 2] + e[ne / 2 + 1]) / 2)
                        bias = np > 0 ? ds / np : 0
                        dv = np > 1 ? (dss - ds * ds / np) / (np - 1) : 0
                        berr = np > 1 ? sqrt((dv > 0 ? dv : 0) / np) : 0
                        printf "| %s | %d | %d | %d | %s | %s | %s |\n", q, T, S, G,
                            (sd >= 0 ? sprintf("%.2g", sd) : "n/a"), (med >= 0 ? sprintf("%.2g", med) : "n/a"),
                            (np > 0 ? sprintf("%+.2g", bias) (np > 1 ? sprintf(" +- %.1g", berr) : "") : "n/a")
                        printf "%d,%s,%s,%s,%d,%d,%d,%d,%s,%s,%s,%s,%d,%s,%s,%d\n", L, (point == "star" ? "wc_star" : "rho_inf"),
                            point, (point == "star" ? "" : wc), T, S, G, n, (sd >= 0 ? sprintf("%.6g", sd) : ""),
                            (med >= 0 ? sprintf("%.6g", med) : ""), est, per, full,
                            (np > 0 ? sprintf("%.6g", bias) : ""), (np > 1 ? sprintf("%.6g", berr) : ""), np >> csv
                    }'
            done
        done
    done
    echo
done

# F1's bias at short T, per point: the largest S's (as `frictris plan`
# takes it), beside the mean over all the groups of every S
echo "## The bias of short runs"
echo
echo "The estimate at T taps minus the same seeds' at $tfull: of the largest S (all the seeds in one group,"
echo "as \`frictris plan\` takes it, spec/ANALYSIS.md, \"Planning\"), with the standard error of the largest S"
echo "that has two pairs or more; and the mean over all the groups of every S, which single seeds dominate."
echo "F1 extrapolates rho(t) to t = inf: where the pile still compacts at T, a short run's extrapolation"
echo "differs from a long one's, a bias that no number of seeds removes; pooled seeds show it most."
echo
echo "| L | quantity, point | T taps | bias, largest S | +- | S | mean over all groups | groups |"
echo "|---|---|---|---|---|---|---|---|"
awk -F, -v tfull="$tfull" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["T"] != tfull && $c["pairs"] > 0 {
        k = $c["L"] SUBSEP $c["quantity"] SUBSEP $c["point"] SUBSEP $c["w_c"] SUBSEP $c["T"]
        if (!(k in sum)) order[++nk] = k
        sum[k] += $c["pairs"] * $c["bias"]; cnt[k] += $c["pairs"]
        if ($c["S"] + 0 > top[k] + 0) { top[k] = $c["S"]; tb[k] = $c["bias"] }
        if ($c["bias_err"] != "" && $c["S"] + 0 > es[k] + 0) { es[k] = $c["S"]; err[k] = $c["bias_err"] }
    }
    END {
        for (i = 1; i <= nk; i++) {
            k = order[i]
            split(k, f, SUBSEP)
            printf "| %s | %s %s%s | %s | %+.3g | %s | %s | %+.3g | %d |\n", f[1], f[2], f[3],
                (f[4] == "" ? "" : " (w_c = " f[4] ")"), f[5], tb[k], (k in err ? sprintf("%.2g", err[k]) : "n/a"),
                top[k], sum[k] / cnt[k], cnt[k]
        }
    }' "$CSV.tmp"
echo

# the planning rule at the largest box: SE(S, T) ~ c(T) / sqrt(S), c(T) from
# the groups' scatter with at least 3 groups
L=${boxes##* }
read -r near below tetris <<<"$(near_far "$L")"
echo "## Planning at L = H = $L"
echo
echo "If the seeds are independent, the standard error of rho_inf near w_c* falls as 1/sqrt(S):"
echo "c = SD x sqrt(S) is then the same for every S. The table gives c for each S with at least 3"
echo "groups (so that the check can be judged), their mean c(T), and the seeds S = (c(T) / E)^2 an"
echo "error E needs, at S x T taps of ${run_seconds[$L]} core-seconds per $taps taps (the bias of a"
echo "short T, above, is not counted here: \`frictris plan\` counts it)."
echo
echo "| T taps | c at each S with G >= 3 | c(T) | E = 0.01 | E = 0.003 | E = 0.001 |"
echo "|---|---|---|---|---|---|"
for T in $tlist; do
    cs=""
    for S in $pslist; do
        [ $((pmax / S)) -ge 3 ] || continue
        vals=$(group_values "L${L}pts" "$near" "$S" "$T")
        cs="$cs $(echo "$vals" | tr ' ' '\n' | cut -d, -f1 | awk -v S="$S" 'NF && $1 != "nan" { n++; s += $1; ss += $1 * $1 }
            END { if (n > 1) printf "%.6g", sqrt((ss - s * s / n) / (n - 1)) * sqrt(S) }')"
    done
    echo "$cs" | tr ' ' '\n' | awk -v T="$T" -v per="${run_seconds[$L]}" -v full="$taps" '
        NF { n++; c += $1; list = list (n > 1 ? ", " : "") sprintf("%.3g", $1) }
        END {
            if (n == 0) { printf "| %d | n/a | n/a | | | |\n", T; exit }
            c /= n
            printf "| %d | %s | %.3g |", T, list, c
            split("0.01 0.003 0.001", E, " ")
            for (k = 1; k <= 3; k++) {
                S = (c / E[k]) ^ 2; S = (S < 1) ? 1 : int(S + 0.999)
                printf " %d seeds, %.1f core-min |", S, S * per * T / full / 60
            }
            printf "\n"
        }'
done
echo
echo "The last column's cost is the compute only; the error of a point's rho_inf is set by the late"
echo "taps (F1 extrapolates), so more taps lower c(T) where rho(t) still compacts, and do nothing for"
echo "a frozen pile (below w_c*: rho_inf is the late mean)."
mv "$CSV.tmp" "$CSV"
