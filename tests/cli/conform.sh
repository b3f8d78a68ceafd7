#!/bin/sh
# conform.sh FRICTRIS VECTORS - frictris conform (FORMATS.md section 10)
# against implementations whose faults are known: frictris itself (every
# case passes), and commands that fail, crash, hang, write garbage or
# depart from one rule.  Checks the exit status, what the report says, the
# JUnit file, --keep's folders, that the time limit ends the command's
# whole process group and that the scratch folder is removed.
#
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -ne 2 ] || [ ! -x "$1" ] || [ ! -d "$2" ]; then
    echo "usage: $0 FRICTRIS VECTORS" >&2
    exit 2
fi
F=$1
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
V=$(cd "$2" && pwd)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-conform-test.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1
mkdir scratch
TMPDIR=$tmp/scratch
export TMPDIR

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
# check WHAT STATUS WANTED-STATUS PATTERN FILE: the status, and PATTERN
# (a fixed string) in FILE
check() {
    if [ "$2" -ne "$3" ]; then
        fail "$1: exit status $2, expected $3"
        sed 's/^/    /' "$5" | head -40
    elif ! grep -qF -- "$4" "$5"; then
        fail "$1: the report does not say '$4'"
        sed 's/^/    /' "$5" | head -40
    else
        ok "$1"
    fi
}
RUN="$F run {scene} --trace {trace} --final-map {map} --draws {draws}"
LOADS="$F loads {map} --set w_c={w_c} --set q={q} > {loads}"

# --- frictris against itself: everything passes -------------------------
"$F" conform --run "$RUN" --loads "$LOADS" --random 40 --seed 3 --vectors "$V" \
    --junit self.xml >self.out 2>self.err
check "frictris conforms to itself (vectors, loads, 40 random scenes)" $? 0 "conform: PASS" self.out
n_traj=$(find "$V/trajectories" -name '*.scene' | wc -l)
n_loads=$(ls "$V/loads" | wc -l)
if grep -q "^vectors: $((n_traj + n_loads)) of $((n_traj + n_loads)) passed" self.out &&
    grep -q "^random (seed 3): 40 of 40 passed" self.out && [ ! -s self.err ]; then
    ok "every trajectory ($n_traj), loads case ($n_loads) and random scene is a case"
else
    fail "the stages' counts"
    tail -12 self.out
fi
if python3 - self.xml "$((n_traj + n_loads))" <<'PY'
import sys, xml.dom.minidom as m
d = m.parse(sys.argv[1])
s = {x.getAttribute("name"): x for x in d.getElementsByTagName("testsuite")}
v, r = s["conform.vectors"], s["conform.random"]
assert v.getAttribute("tests") == sys.argv[2] and v.getAttribute("failures") == "0"
assert r.getAttribute("tests") == "40" and len(r.getElementsByTagName("testcase")) == 40
PY
then ok "the JUnit file parses, one test case per vector and per scene"; else fail "the JUnit file"; fi
if [ -z "$(ls scratch)" ]; then ok "the scratch folder is removed"; else fail "scratch left: $(ls scratch)"; fi

# --- a command that departs from one rule: schedule = move read as tap ----
"$F" conform --no-vectors --random 40 --run "$F run {scene} --set schedule=tap --trace {trace} --final-map {map} --draws {draws}" \
    --keep kept --junit move.xml >move.out 2>&1
check "a misreading of R11(b) is found" $? 1 "first differing draw: record" move.out
check "... shrunk" 1 1 "shrunk in" move.out
check "... the rule named" 1 1 "governed by: R11(c)" move.out
check "... the table names the area" 1 1 "R11-R13" move.out
check "... the rest of the scenes skipped" 1 1 "the rest not run after the first divergence" move.out
k=$(ls -d kept/random-* 2>/dev/null | head -1)
if [ -n "$k" ] && [ -f "$k/scene" ] && [ -f "$k/frictris.draws" ] && [ -f "$k/impl.draws" ] &&
    [ -f "$k/report.txt" ] && grep -q "schedule = move" "$k/scene"; then
    ok "--keep holds the shrunk scene, both outputs and the report ($k)"
else
    fail "--keep: $(ls -R kept 2>&1 | head)"
fi
if grep -q '<skipped' move.xml && grep -q '<failure message="the model departs' move.xml; then
    ok "the JUnit file has the failure and the skipped scenes"
else
    fail "the JUnit file of a divergence"
fi
# the shrunk scene fails again on its own: the report is reproducible
"$F" run "$k/scene" --trace a.csv --draws a.draws 2>/dev/null
"$F" run "$k/scene" --set schedule=tap --trace b.csv --draws b.draws 2>/dev/null
if ! cmp -s a.draws b.draws; then ok "the kept scene reproduces the divergence"; else fail "the kept scene passes"; fi

# --- commands that fail, crash, hang or write garbage --------------------
"$F" conform --no-vectors --random 2 --run 'echo "no such model" >&2; exit 4; {scene} {trace} {map}' >fail.out 2>&1
check "a failing command" $? 1 "FAIL the command: exit status 4" fail.out
check "... its standard error quoted" 1 1 "no such model" fail.out
check "... shrunk to the smallest box" 1 1 "# L=2 H=1" fail.out
"$F" conform --no-vectors --random 1 --run 'kill -SEGV $$; {scene} {trace} {map}' >segv.out 2>&1
check "a crashing command" $? 1 "killed by signal 11" segv.out
start=$(date +%s)
nap=1$$ # a sleep of its own, unlike any other test's running beside this one
"$F" conform --no-vectors --random 1 --timeout 1 --run "sleep $nap & sleep $nap; : {scene} {trace} {map}" >hang.out 2>&1
st=$?
check "a hanging command" $st 1 "no result within 1 s (killed)" hang.out
if [ $(($(date +%s) - start)) -lt 60 ]; then ok "... shrinking a hang is bounded (10 tries)"; else fail "a hang took $(($(date +%s) - start)) s"; fi
sleep 0.2
if ! pgrep -f "^sleep $nap\$" >/dev/null; then ok "... its whole process group is killed"; else fail "sleep $nap still runs"; pkill -f "^sleep $nap\$"; fi
"$F" conform --no-vectors --random 1 --run 'printf "\001\377garbage\n" > {trace}; : > {map}; : {scene}' >junk.out 2>&1
check "garbage output" $? 1 "FAIL trace impl.csv:1: first divergence at the header" junk.out
check "... the map that does not read" 1 1 "FAIL map impl.map" junk.out
"$F" conform --no-vectors --random 1 --run ': {scene} {trace} {map}' >none.out 2>&1
check "no output written" $? 1 "FAIL trace impl.csv: not written" none.out
"$F" conform --no-vectors --random 1 --run "$F run {scene} --trace {trace} --final-map {map}; sed -i 's/^0,/0.0,/' {trace}" >fmt.out 2>&1
check "a spelling difference is format only" $? 1 "format only" fmt.out
# the loads stage, against a command that forgets q
"$F" conform --random 0 --vectors "$V" --run "$RUN" --loads "$F loads {map} --set w_c={w_c} > {loads}; : {q}" >q.out 2>&1
check "a loads command that ignores q" $? 1 "FAIL loads/" q.out
check "... in R9-R10" 1 1 "governed by: R9" q.out
# braces of the shell and of awk pass through the template
"$F" conform --no-vectors --random 2 --run "{ $F run {scene} --trace {trace} --final-map {map}; } && awk '{print \$0}' {trace} >/dev/null" >brace.out 2>&1
check "the shell's and awk's braces pass" $? 0 "conform: PASS" brace.out
# the JUnit file of each kind of failure parses and names it
"$F" conform --no-vectors --random 1 --junit fail.xml --run 'echo "<&\"x\">" >&2; exit 4; {scene} {trace} {map}' >/dev/null 2>&1
"$F" conform --no-vectors --random 1 --timeout 1 --junit hang.xml --run 'sleep 5; : {scene} {trace} {map}' >/dev/null 2>&1
"$F" conform --no-vectors --random 1 --junit none.xml --run ': {scene} {trace} {map}' >/dev/null 2>&1
"$F" conform --no-vectors --random 1 --junit fmt.xml --run "$F run {scene} --trace {trace} --final-map {map}; sed -i 's/^0,/0.0,/' {trace}" >/dev/null 2>&1
for k in "fail:the command failed" "hang:the command did not end in time" "none:an output was not written" "fmt:format only"; do
    x=${k%%:*} m=${k#*:}
    if python3 -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$x.xml" 2>/dev/null && grep -q "failure message=\"$m" "$x.xml"; then
        ok "JUnit: '$m' in a file that parses"
    else
        fail "JUnit of $x: $(head -c 600 "$x.xml")"
    fi
done
"$F" conform --no-vectors --random 1 --run 'no-such-implementation-x {scene} {trace} {map}' >nf.out 2>&1
check "a command that is not found" $? 1 "exit status 127 (command not found)" nf.out
mkdir "it's a folder"
TMPDIR="$tmp/it's a folder" "$F" conform --no-vectors --random 2 --run "$RUN" >quote.out 2>&1
check "a scratch folder whose path holds a quote" $? 0 "conform: PASS" quote.out
TMPDIR=/nonexistent-folder "$F" conform --no-vectors --random 1 --run "$RUN" >notmp.out 2>&1
check "TMPDIR that does not exist: /tmp instead" $? 0 "conform: PASS" notmp.out
# folders that are not the vectors conform needs
mkdir -p novec/trajectories lvec/trajectories
cp "$V/trajectories/H1.scene" lvec/trajectories/
echo '{"cases": [{"name": "x"}]}' >lvec/loads.json
"$F" conform --vectors novec --run "$RUN" >nv.out 2>nv.err
check "a vectors' folder without trajectories" $? 2 "no trajectory (NAME.scene)" nv.err
"$F" conform --vectors novec --run "$RUN" --loads "$LOADS" >nv.out 2>nv.err
check "--loads without loads.json" $? 2 "--loads needs the loads vectors' index" nv.err
"$F" conform --vectors lvec --run "$RUN" --loads "$LOADS" >lv.out 2>lv.err
check "a loads.json that is not the vectors' index" $? 2 "not the loads vectors' index" lv.err
# outputs inside the vectors, which conform reads: refused, nothing written
cp -R "$V" vec
"$F" conform --vectors vec --run "$RUN" --junit vec/trajectories/H1.csv >in.out 2>in.err
st=$?
if [ $st -eq 2 ] && [ ! -s in.out ] && cmp -s vec/trajectories/H1.csv "$V/trajectories/H1.csv" &&
    grep -q "error: --junit is inside the vectors' folder vec, which conform reads" in.err; then
    ok "--junit inside the vectors is refused"
else
    fail "--junit inside the vectors: status $st, $(cat in.err)"
fi
"$F" conform --vectors vec --run "$RUN" --keep vec/failures >in.out 2>in.err
if [ $? -eq 2 ] && [ ! -e vec/failures ]; then ok "--keep inside the vectors is refused"; else fail "--keep inside the vectors"; fi
rm -rf vec
# hostile commands (issue 11's hostile pass)
mkfifo_cmd="$F run {scene} --trace {trace} --final-map {map}; rm {map}; mkfifo {map}"
timeout 60 "$F" conform --no-vectors --random 1 --timeout 5 --run "$mkfifo_cmd" >fifo.out 2>&1
check "a FIFO in place of an output is refused, not waited on" $? 1 "FAIL map impl.map: cannot be read" fifo.out
"$F" conform --no-vectors --random 3 --keep kept2 --run "echo garbage > frictris.csv; $F run {scene} --trace {trace} --final-map {map}; echo edited >> {scene}" >own.out 2>&1
check "what the command writes in its folder does not reach frictris's outputs" $? 0 "conform: PASS" own.out
"$F" conform --no-vectors --random 1 --keep kept3 --run "echo 'MALICIOUS EDIT' > {scene}; exit 1; : {trace} {map}" >edit.out 2>&1
if ! grep -q "^    MALICIOUS" edit.out && grep -q "^width = " kept3/random-0/scene && ! grep -q MALICIOUS kept3/random-0/scene; then
    ok "the report and --keep show the scene as it was run, not as the command left it"
else
    fail "the edited scene is reported or kept"
fi
"$F" conform --no-vectors --random 1 --run "head -c 3000000 /dev/zero | tr '\\0' x >&2; echo LAST LINE >&2; exit 1; : {scene} {trace} {map}" >big.out 2>&1
check "the end of a large standard error is quoted" $? 1 "LAST LINE" big.out
"$F" conform --no-vectors --random 2 --run "$F run {scene} --trace {trace} --final-map {map}" <&- >closed.out 2>&1
check "conform's standard input closed: the command still gets /dev/null" $? 0 "conform: PASS" closed.out
"$F" conform --no-vectors --random 2 --run "$F run {scene} --trace {trace} --final-map {map}" 2>&- >closed2.out
check "conform's standard error closed" $? 0 "conform: PASS" closed2.out
# ... and the command's own streams are the files and /dev/null all the same
"$F" conform --no-vectors --random 1 --run 'readlink /proc/self/fd/0 >&2; echo to-stderr >&2; exit 3; : {scene} {trace} {map}' <&- 2>&- >closed3.out
check "conform's stdin and stderr closed: the command's stdin is /dev/null" $? 1 "/dev/null" closed3.out
check "... and its standard error reaches the report" 1 1 "to-stderr" closed3.out
for sig in INT TERM; do
    nap=2$$
    "$F" conform --no-vectors --random 5 --run "sleep $nap; : {scene} {trace} {map}" >sig.out 2>sig.err &
    pid=$!
    sleep 1
    kill -$sig $pid
    wait $pid
    st=$?
    sleep 0.2
    if [ $st -gt 128 ] && grep -q "interrupted by signal" sig.err && [ -z "$(ls scratch)" ] &&
        ! pgrep -f "^sleep $nap\$" >/dev/null; then
        ok "SIG$sig: the command killed, the scratch folder removed, conform ended by the signal ($st)"
    else
        fail "SIG$sig: status $st, $(cat sig.err), scratch: $(ls scratch)"
        pkill -f "^sleep $nap\$"
    fi
done
if [ -z "$(ls scratch)" ]; then ok "no scratch folder left by the failing runs"; else fail "scratch left: $(ls scratch)"; fi

# --- a hostile command: it removes the folder above its own (where
# frictris's outputs and the scene as written lie); the report's shrunk
# scene comes from conform's memory, not from a file the command reached
"$F" conform --no-vectors --random 1 \
    --run 'p=$(cd .. && pwd); rm -rf "$p"; exit 1; : {scene} {trace} {map}' >gone.out 2>gone.err
st=$?
if [ $st -eq 1 ] && sed -n '/shrunk in [0-9]* runs to this scene:/{n;p;}' gone.out | grep -q '^    # L=2 H=1' &&
    grep -q '^    width = 2$' gone.out && grep -q '^    init = ground$' gone.out; then
    ok "a command that removes its parent folder: the report still has the shrunk scene"
else
    fail "a command that removes its parent folder: status $st, report:"
    sed 's/^/    /' gone.out | head -20
fi
if [ -z "$(ls scratch)" ]; then ok "... and no scratch folder is left"; else fail "scratch left: $(ls scratch)"; fi

[ $fails -eq 0 ] || { echo "$fails checks failed"; exit 1; }
echo "all checks passed"
