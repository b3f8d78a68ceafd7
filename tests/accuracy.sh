#!/usr/bin/env bash
# accuracy.sh FRICTRIS OUT [--quick] - statistical accuracy against compute
# (`make accuracy`): how the standard errors of rho_inf (F1) and of w_c*
# (F2) fall with seeds and taps, for L = 40 and L = 100, near w_c* and far
# from it.  Prints a Markdown report on stdout (spec/reports/bench/ keeps
# one); the sweeps stay in OUT, and a second run reuses them (sweeps resume).
#
# Method (spec/ANALYSIS.md, "--seeds" and "--taps"): one sweep per box, every
# w_c of the paper's grid, S_MAX = 12 seeds, 10^4 taps, engine = fast.  For
# S seeds and T taps, the 12 replicates are cut into 12/S disjoint groups;
# each group is fitted alone (frictris fit --sweep DIR --seeds g*S:S --taps
# T).  The standard deviation of the groups' estimates is the standard
# error that S seeds of T taps achieve (measured, not modelled); it is
# printed beside the median of the fits' own error bars, with the number of
# groups it rests on (its own relative uncertainty is about 1/sqrt(2(G-1))).
#
# The same rows, machine-readable, go to OUT/accuracy.csv (spec/ANALYSIS.md,
# "Planning"; `frictris plan` embeds the committed copy): one row per
# quantity, point, T and S with columns L, quantity (rho_inf or wc_star),
# point (near, below, inf or star), w_c (the point's; empty for w_c*), T, S,
# G, n (the groups whose fit gave a value), sd (their scatter; empty when
# n < 2), fit_error (the median of the fits' own error
# bars; empty if none), estimates (the groups' values, space-separated),
# core_seconds (one run of run_taps taps at L, core-seconds) and run_taps.
set -euo pipefail
F=$1
OUT=$2
QUICK=${3:-}
mkdir -p "$OUT/fits"
if [ "$QUICK" = --quick ]; then # a smoke test of the script: meaningless numbers
    boxes="12 16"; smax=4; taps=300; tlist="100 300"; slist="1 2 4"
else
    boxes="40 100"; smax=12; taps=10000; tlist="1000 3000 10000"; slist="1 2 3 4 6 12"
fi

fracs="0.05 0.1 0.2 0.3 0.4 0.5 0.6 0.8 1 1.5 3"
declare -A run_seconds
CSV="$OUT/accuracy.csv"
echo "L,quantity,point,w_c,T,S,G,n,sd,fit_error,estimates,core_seconds,run_taps" >"$CSV.tmp"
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
    # the time per run, from the runs this invocation makes (a resumed sweep
    # makes fewer; one that makes none keeps the time recorded before)
    before=0
    [ -d "$OUT/L$L/runs" ] && before=$(find "$OUT/L$L/runs" -name '*.csv' | wc -l)
    start=$(date +%s.%N)
    "$F" sweep "$OUT/L$L.sweep" -j "$(nproc)" >/dev/null
    end=$(date +%s.%N)
    made=$(($(find "$OUT/L$L/runs" -name '*.csv' | wc -l) - before))
    if [ "$made" -gt 0 ]; then
        awk -v a="$start" -v b="$end" -v n="$made" -v j="$(nproc)" 'BEGIN { printf "%.3f\n", (b - a) * j / n }' >"$OUT/L$L.seconds"
    fi
    run_seconds[$L]=$(cat "$OUT/L$L.seconds" 2>/dev/null || echo nan)
done

# fit_group L S T G: fits replicates G*S .. G*S+S-1, first T taps
fit_group() {
    local d="$OUT/fits/L$1-S$2-T$3-G$4"
    if [ ! -f "$d/thresholds.csv" ]; then
        "$F" fit --sweep "$OUT/L$1" --seeds "$(($4 * $2)):$2" --taps "$3" --out "$d" >/dev/null 2>"$d.log" ||
            { echo "fit failed: $d (see $d.log)" >&2; exit 1; }
    fi
    echo "$d"
}

# column_of FILE KEY VALUE A B: "A,B" of the first row of the CSV table FILE
# whose column KEY is VALUE (KEY empty: the first row), columns found by name
column_of() {
    awk -F, -v key="$2" -v val="$3" -v a="$4" -v b="$5" '
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        key == "" || $c[key] == val { print $c[a] "," $c[b]; exit }' "$1"
}

# the w_c of a point: near w_c* (0.5 L, w_c* is about 0.45 L), far below
# (0.2 L), the Tetris limit (inf)
near_far() { awk -v L="$1" 'BEGIN { printf "%d %d inf", int(0.5 * L + 0.5), int(0.2 * L + 0.5) }'; }

echo "# Statistical accuracy against compute"
echo
echo "frictris $("$F" --version | awk '{print $2}'), $(date -u '+%Y-%m-%d'), engine = fast, on this machine ($(nproc) cores)."
echo "Method: tests/accuracy.sh (sweeps of $smax seeds x $taps taps per w_c of the paper's grid; for S seeds"
echo "and T taps the replicates are cut into $smax/S disjoint groups, each fitted alone; SD = the scatter of"
echo "the groups' estimates, the measured standard error; fit = the median of the fits' own error bars; G = groups)."
echo "An SD over G groups is itself uncertain by a factor of about 1 +- 1/sqrt(2(G-1)): +-71% at G = 2,"
echo "+-41% at G = 4, +-21% at G = 12. A fit's error bar can be far off (F1 on one noisy trace can"
echo "leave a parameter undetermined): the SD is the measurement, the median fit error a comparison."
echo
for L in $boxes; do
    read -r near below tetris <<<"$(near_far "$L")"
    echo "## L = H = $L (one run of $taps taps: ${run_seconds[$L]} s of one core)"
    echo
    echo "| quantity | T taps | S seeds | G | SD over groups | mean fit error |"
    echo "|---|---|---|---|---|---|"
    for item in "$near:near:rho_inf at w_c = $near (near w_c*)" "$below:below:rho_inf at w_c = $below (below w_c*)" \
                "inf:inf:rho_inf at w_c = inf" "star:star:w_c* (F2)"; do
        wc=${item%%:*}
        rest=${item#*:}
        point=${rest%%:*}
        what=${rest#*:}
        for T in $tlist; do
            for S in $slist; do
                G=$((smax / S))
                vals=""
                for ((g = 0; g < G; g++)); do
                    d=$(fit_group "$L" "$S" "$T" "$g")
                    if [ "$wc" = star ]; then
                        v=$(column_of "$d/thresholds.csv" '' '' wc_star wc_star_err)
                    else
                        v=$(column_of "$d/points.csv" w_c "$wc" rho_inf rho_inf_err)
                    fi
                    vals="$vals $v"
                done
                echo "$vals" | tr ' ' '\n' | awk -F, -v q="$what" -v T="$T" -v S="$S" -v G="$G" \
                    -v csv="$CSV.tmp" -v L="$L" -v point="$point" -v wc="$wc" -v per="${run_seconds[$L]}" -v full="$taps" '
                    NF == 2 && $1 != "nan" && $1 != "" { n++; s += $1; ss += $1 * $1; est = est (n > 1 ? " " : "") $1; if ($2 != "nan" && $2 != "") e[++ne] = $2 + 0 }
                    END {
                        sd = (n > 1) ? sqrt((ss - s * s / n) / (n - 1)) : -1
                        for (i = 2; i <= ne; i++) { v = e[i]; for (j = i - 1; j >= 1 && e[j] > v; j--) e[j + 1] = e[j]; e[j + 1] = v }
                        med = ne == 0 ? -1 : (ne % 2 ? e[(ne + 1) / 2] : (e[ne / 2] + e[ne / 2 + 1]) / 2)
                        printf "| %s | %d | %d | %d | %s | %s |\n", q, T, S, G,
                            (sd >= 0 ? sprintf("%.2g", sd) : "n/a"), (med >= 0 ? sprintf("%.2g", med) : "n/a")
                        printf "%d,%s,%s,%s,%d,%d,%d,%d,%s,%s,%s,%s,%d\n", L, (point == "star" ? "wc_star" : "rho_inf"),
                            point, (point == "star" ? "" : wc), T, S, G, n, (sd >= 0 ? sprintf("%.6g", sd) : ""),
                            (med >= 0 ? sprintf("%.6g", med) : ""), est, per, full >> csv
                    }'
            done
        done
    done
    echo
done

# the planning rule at the largest box: SE(S, T) ~ c(T) / sqrt(S), c(T) from
# the groups' scatter with the most groups that still have S >= 2
L=${boxes##* }
read -r near below tetris <<<"$(near_far "$L")"
echo "## Planning at L = H = $L"
echo
echo "If the seeds are independent, the standard error of rho_inf near w_c* falls as 1/sqrt(S):"
echo "c = SD x sqrt(S) is then the same for every S. The table gives c for each S with at least 3"
echo "groups (so that the check can be judged), their mean c(T), and the seeds S = (c(T) / E)^2 an"
echo "error E needs, at S x T taps of ${run_seconds[$L]} core-seconds per $taps taps."
echo
echo "| T taps | c at S = 1, 2, 3, 4 | c(T) | E = 0.01 | E = 0.003 | E = 0.001 |"
echo "|---|---|---|---|---|---|"
for T in $tlist; do
    cs=""
    for S in $slist; do
        G=$((smax / S))
        [ "$G" -ge 3 ] || continue
        vals=""
        for ((g = 0; g < G; g++)); do
            d=$(fit_group "$L" "$S" "$T" "$g")
            vals="$vals $(column_of "$d/points.csv" w_c "$near" rho_inf rho_inf | cut -d, -f1)"
        done
        cs="$cs $(echo "$vals" | tr ' ' '\n' | awk -v S="$S" 'NF && $1 != "nan" { n++; s += $1; ss += $1 * $1 }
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
