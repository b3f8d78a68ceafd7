#!/bin/sh
# plan.sh FRICTRIS - frictris plan (spec/ANALYSIS.md, "Planning") on the
# accuracy measurements built in: every point and quantity gives a plan
# (exit 0, nothing on stderr) whose predicted standard error is at most the
# target, the default point is near w_c* (round(0.5 L)), a width between
# the measured ones mixes their laws, and --fit-alpha fits S's exponent.
# The refusals are in tests/bad-inputs/CATALOGUE.
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-plan.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# plan_ok NAME TARGET ARGS...: exit 0, empty stderr, the plan's lines, and
# the predicted standard error <= the target
plan_ok() {
    name=$1 target=$2
    shift 2
    "$F" plan "$@" >"$tmp/out" 2>"$tmp/err"
    st=$?
    if [ $st -ne 0 ] || [ -s "$tmp/err" ]; then
        fail "$name: exit $st, $(cat "$tmp/err")"
        return
    fi
    for line in '^target: ' '^plan: [0-9]* seeds x [0-9]*00 taps$' '^predicted standard error: ' \
        '^seeds needed at ' '^CPU time: .* core-seconds +- .* s wall at -j ' \
        '^CPU time the target needs: ' '^bias of .* against 10000 taps (measured' \
        '^assumed bias at [0-9]* taps: ' '^law at L = ' '^data: spec/reports/bench/accuracy-'; do
        grep -q "$line" "$tmp/out" || fail "$name: no line $line"
    done
    # the bias rule (without --taps): T at or above the floor, the bias
    # assumed there at most half the target
    if grep -q '^bias rule: ' "$tmp/out"; then
        floor=$(sed -n 's/^bias rule: T >= \([0-9]*\),.*/\1/p' "$tmp/out")
        taps=$(sed -n 's/^plan: [0-9]* seeds x \([0-9]*\) taps$/\1/p' "$tmp/out")
        bias=$(sed -n 's/^assumed bias at [0-9]* taps: \([^ ]*\) .*/\1/p' "$tmp/out")
        awk -v f="$floor" -v t="$taps" -v b="$bias" -v e="$target" \
            'BEGIN { if (b < 0) b = -b; exit !(f + 0 > 0 && t + 0 >= f + 0 && b <= e / 2) }' ||
            fail "$name: the bias rule: floor $floor, T $taps, bias $bias, target $target"
    fi
    se=$(sed -n 's/^predicted standard error: \([^ ]*\) .*/\1/p' "$tmp/out")
    awk -v se="$se" -v t="$target" 'BEGIN { exit !(se + 0 > 0 && se + 0 <= t + 0) }' &&
        ok "$name: $(grep '^plan:' "$tmp/out"), SE $se <= $target" || fail "$name: SE $se > $target"
}

plan_ok near-100 0.01 --target rho_inf:0.01 --width 100
# the validation (spec/reports/bench/plan-2026-12-23.md) met the predictions
# within their uncertainty: no caution line any more
grep -q '^caution' "$tmp/out" && fail "near w_c*: a caution" || ok "near w_c*: no caution"
grep -q 'w_c = 50 (near w_c\*: round(0.5 L))' "$tmp/out" && ok "the default point is near w_c*" ||
    fail "default point: $(head -n 1 "$tmp/out")"
"$F" plan --width 100 --wc 50 --target rho_inf:0.01 | cmp -s - "$tmp/out" &&
    ok "--wc 50 at L = 100 is the default" || fail "--wc 50 differs from the default"
plan_ok near-100-tight 0.005 --target rho_inf:0.005 --width 100
# the bias rule near w_c* at L = 100: +0.072 at 1000 taps and +0.020 at 3000
# (accuracy-2026-12-24.md) exceed 0.01/2, so T = 10^4; --taps 1000 plans
# the seeds alone and says that its bias is beyond target/2
plan_ok near-100-rule 0.01 --target rho_inf:0.01 --width 100
grep -q '^plan: [0-9]* seeds x 10000 taps$' "$tmp/out" && grep -q '^bias rule: T >= 10000, ' "$tmp/out" &&
    ok "near w_c*: the bias rule takes 10^4 taps" || fail "near w_c*: $(grep '^plan\|^bias' "$tmp/out")"
plan_ok near-100-short 0.01 --target rho_inf:0.01 --width 100 --taps 1000
grep -q '^assumed bias at 1000 taps: +0.07[0-9]* (as measured at 1000 taps): beyond target/2' "$tmp/out" &&
    ! grep -q '^bias rule' "$tmp/out" && ok "--taps 1000: its bias said" ||
    fail "--taps 1000: $(grep '^assumed' "$tmp/out")"
plan_ok near-100-between 0.05 --target rho_inf:0.05 --width 100 --taps 5000
grep -q '^assumed bias at 5000 taps: +0.02 (as measured at 3000 taps)$' "$tmp/out" &&
    ok "--taps 5000: the bias of 3000 taps" || fail "--taps 5000: $(grep '^assumed' "$tmp/out")"
plan_ok below-100 0.01 --target rho_inf:0.01 --width 100 --wc 20
grep -q 'below w_c\*' "$tmp/out" && ok "--wc 20: below w_c*" || fail "--wc 20: $(head -n 1 "$tmp/out")"
plan_ok below-100-near-fraction 0.01 --target rho_inf:0.01 --width 100 --wc 24
plan_ok inf-40 0.01 --target rho_inf:0.01 --width 40 --wc inf
grep -q 'w_c = inf$' "$tmp/out" && ok "--wc inf" || fail "--wc inf: $(head -n 1 "$tmp/out")"
# at inf, L = 100: -0.0066 at 1000 taps exceeds 0.01/2, -0.0005 at 3000 does not
plan_ok inf-100-rule 0.01 --target rho_inf:0.01 --width 100 --wc inf
grep -q '^bias rule: T >= 3000, ' "$tmp/out" && ok "inf: the bias rule takes T >= 3000" ||
    fail "inf: $(grep '^bias rule' "$tmp/out")"
plan_ok star-100 1 --target wc_star:1 --width 100
grep -q '(F2)$' "$tmp/out" && ok "wc_star: F2" || fail "wc_star: $(head -n 1 "$tmp/out")"
plan_ok fit-alpha 0.01 --target rho_inf:0.01 --width 100 --fit-alpha
grep -q 'alpha = [0-9.]* +- ' "$tmp/out" && ok "--fit-alpha: alpha fitted" || fail "--fit-alpha: no alpha"
plan_ok mixed-60 0.01 --target rho_inf:0.01 --width 60
[ "$(grep -c '^law at L = ' "$tmp/out")" = 2 ] && grep -q '^L = 60: ln SE mixed in ln L, 0.443 of the way' "$tmp/out" &&
    ok "L = 60: the laws of 40 and 100 mixed" || fail "L = 60: $(cat "$tmp/out")"
plan_ok one-law-40 0.02 --target rho_inf:0.02 --width 40
[ "$(grep -c '^law at L = ' "$tmp/out")" = 1 ] && ok "L = 40: one law" || fail "L = 40: laws"

[ "$fails" -eq 0 ] && echo "plan: all passed" || echo "plan: $fails failed"
[ "$fails" -eq 0 ]
