#!/bin/sh
# paper.sh FRICTRIS - frictris paper end to end on its tiny preset (seconds,
# not physics): every figure is a PNG, every plot has its CSV data and
# gnuplot script beside it, the report has its table and shows every figure,
# and a second run resumes (redoes no run) and gives the same tables.
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-paper.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$F" paper --tiny --out "$tmp/p" -j 2 >"$tmp/out.txt" 2>"$tmp/err.txt"
st=$?
[ $st -eq 0 ] && ok "paper --tiny finished" || { fail "paper --tiny: exit $st: $(tail -n 3 "$tmp/err.txt")"; exit 1; }
fig=$tmp/p/figures
png_sig=$(printf '\211PNG\r\n\032\n' | od -An -c | tr -d ' \n')
for f in fig1-rain-grains fig1-rain-frozen-wc12 fig2-wc2 fig2-wc64 fig2-wc12-frozen fig3-rho-t \
         fig4-rho-inf fig5-wcstar fig6-collapse fig7-janssen fig8-mobility fig9-beta fig10-beta-study; do
    if [ -s "$fig/$f.png" ] && [ "$(head -c 8 "$fig/$f.png" | od -An -c | tr -d ' \n')" = "$png_sig" ]; then
        ok "$f.png is a PNG"
    else
        fail "$f.png missing or not a PNG"
    fi
done
for gp in fig3-rho-t fig4-rho-inf fig5-wcstar fig6-collapse fig7-janssen fig8-mobility fig9-beta fig10-beta-study; do
    [ -s "$fig/$gp.gp" ] || fail "$gp.gp missing"
    for data in $(grep -o "'fig[0-9]*-[a-z0-9-]*\.csv'" "$fig/$gp.gp" | tr -d "'" | sort -u); do
        [ -s "$fig/$data" ] || fail "$gp.gp plots $data, which is missing"
    done
done
ok "every plot's script and data are beside it"
if [ -s "$fig/gnuplot.log" ] && grep -v 'warning' "$fig/gnuplot.log" | grep -q .; then
    fail "gnuplot: $(grep -v warning "$fig/gnuplot.log" | head -n 2)"
else
    ok "gnuplot reported no error (warnings: $(grep -c warning "$fig/gnuplot.log" 2>/dev/null || echo 0))"
fi
r=$tmp/p/report.md
grep -q '^| fill fraction of the rain' "$r" && grep -q '^| w_c\* / L (F3' "$r" && grep -q '^| beta above' "$r" &&
    ok "report.md has the comparison table" || fail "report.md lacks rows of its table"
# both readings of the rain (MODEL.md R8), F6's table and sentence, F7's table
grep -q '^| quantity | rain_stop = full | rain_stop = first_reject |' "$r" &&
    grep -qx 'rain_stop = first_reject' "$tmp/p/first_reject/sweeps/base.scene" &&
    ! grep -q 'rain_stop' "$tmp/p/sweeps/base.scene" &&
    ok "report.md sets the two readings of the rain side by side" || fail "the second reading"
grep -q "^| the bottom quarter's rho(0) .* identical" "$r" && ok "the bottom's rho(0) is the same in both readings" ||
    fail "rho(0): $(grep "rho(0)" "$r")"
[ "$(grep -cE '^\| [A-Za-z0-9_>=-]+ \| (16|20) \| ' "$r")" = 18 ] && grep -q "^\*\*The paper's order" "$r" &&
    ok "F6: 9 choices x 2 boxes, and the sentence on the paper's order" || fail "F6's table"
grep -q '^| L | w_c\* | R at w_c\* | h (rows) | Janssen, chi = 1 row | x_zero |' "$r" && ok "F7's table at w_c*" || fail "F7's table"
# ANALYSIS.md 2.0.0: the verdict, A5's check, F8's table, the rise, the shape, the duplicates
for h in "## What the model reproduces, and what it does not" "## rho_inf: where the runs settle (A5, F8)" \
         "## Thresholds (F2 per box, F3)" "## The rise (measured directly)" \
         "## The box's shape: does w_c\* follow the height or the width?" "## Duplicates of the Tetris limit (D)"; do
    grep -q "^$h" "$r" && ok "report.md: $h" || fail "report.md lacks '$h'"
done
grep -q '^\*\*The rule checked against runs 2 times longer\*\*' "$r" && grep -q '^| 20 | inf | plateau |' "$r" &&
    ok "A5's check against the long runs" || fail "A5's check"
[ "$(grep -c '^| W | H | w_c\* |' "$r")" = 1 ] && [ -s "$tmp/p/analysis-shape/thresholds.csv" ] &&
    [ "$(wc -l <"$tmp/p/analysis-shape/thresholds.csv" | tr -d ' ')" = 8 ] && ok "the box's shape: 7 boxes" ||
    fail "the box's shape"
! grep -q 'nan' "$r" && ok "report.md prints no nan" || fail "report.md prints nan: $(grep -m1 nan "$r")"
grep -q 'figures/fig2-panels.png' "$r" && [ -s "$fig/fig2-panels.png" ] && ok "figure 2's panels carry their w_c" ||
    fail "fig2-panels.png"
for t in mobility-study.csv; do
    [ -s "$tmp/p/analysis-mobility/$t" ] && [ -s "$tmp/p/first_reject/analysis-mobility/$t" ] || fail "$t missing"
done
[ "$(wc -l <"$tmp/p/analysis-mobility/mobility-study.csv" | tr -d ' ')" -gt 100 ] && ok "mobility-study.csv: a row per point and choice" ||
    fail "mobility-study.csv rows"
for f in $(grep -o 'figures/[a-z0-9-]*\.png' "$r" | sort -u); do
    [ -s "$tmp/p/$f" ] || fail "report.md shows $f, which is missing"
done
ok "every figure the report shows exists"
for t in points.csv thresholds.csv summary.txt walls.csv walls_at_threshold.csv; do
    [ -s "$tmp/p/analysis/$t" ] || fail "analysis/$t missing"
done
# the sweeps run with engine = fast (sweeps/base.scene); a run redone alone
# with the reference engine gives the same trace (MODEL.md R14)
grep -qx 'engine = fast' "$tmp/p/sweeps/base.scene" && grep -qx 'scene = base.scene' "$tmp/p/sweeps/L12.sweep" &&
    ok "the sweeps start from base.scene, engine = fast" || fail "base.scene"
"$F" run --set width=12 --set height=12 --set w_c=1 --set taps=400 --set seed=2 \
    --set record=rho,mu,R,phi,N,mu_pile >"$tmp/alone.csv" 2>/dev/null
cmp -s "$tmp/alone.csv" "$tmp/p/runs/L12/runs/width=12_height=12_w_c=1_taps=400_seed=2.csv" &&
    ok "a paper run redone alone with engine = ref is identical" || fail "engine = ref differs from the paper's run"
# a second run resumes: no run redone, the same tables
# (the traces: runs/SWEEP/runs/NAME.csv; each sweep rewrites its index.csv)
before=$(find "$tmp/p/runs" -path '*/runs/*/runs/*.csv' -newer "$tmp/p/report.md" | wc -l | tr -d ' ')
cp "$tmp/p/analysis/points.csv" "$tmp/points.1"
sleep 1
"$F" paper --tiny --out "$tmp/p" -j 2 >/dev/null 2>&1 || fail "second run"
redone=$(find "$tmp/p/runs" -path '*/runs/*/runs/*.csv' -newer "$tmp/points.1" | wc -l | tr -d ' ')
[ "$before" = 0 ] && [ "$redone" = 0 ] && ok "a second run redoes no run" || fail "a second run redid $redone runs"
cmp -s "$tmp/points.1" "$tmp/p/analysis/points.csv" && ok "and gives the same tables" || fail "tables differ on the second run"
# --report-only: the figures and the report again, from the analyses, no run
# and no fit redone
rm "$r"
cp "$tmp/p/analysis-mobility/mobility-study.csv" "$tmp/study.1"
sleep 1
"$F" paper --tiny --out "$tmp/p" --report-only >/dev/null 2>&1 && [ -s "$r" ] &&
    [ -z "$(find "$tmp/p" -path '*/analysis*' -newer "$tmp/study.1")" ] &&
    ok "--report-only redraws the report from the analyses as they are" || fail "--report-only"
"$F" paper --bogus >/dev/null 2>&1
[ $? -eq 2 ] && ok "bad usage: exit 2" || fail "bad usage"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
