#!/usr/bin/env bash
# scripts/equivalence through the real binary, both revisions given as binaries (no build): the
# same binary twice gives identical missions (a difference of 0), a verdict from `ctxsar
# experiment equivalence` (a margin of 0.1 % is far too narrow for 3 seeds: exit 1, "not shown
# equivalent"), the .md and .json written; experiments of other settings are refused (exit 2).
#   equivalence_script.sh CTXSAR WORKDIR OUT
set -euo pipefail
ctxsar=$1
cd "$2"
out=$3
rm -rf "$out"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
code=0
scripts/equivalence HEAD --seeds 3 --duration 30 --jobs 2 --margin 0.001 --base-binary "$ctxsar" \
  --new-binary "$ctxsar" --out "$out" > "$out.log" 2>&1 || code=$?
[ $code -eq 1 ] || fail "exit $code, expected 1 (not shown equivalent): $(tail -5 "$out.log")"
grep -q 'Verdict: not shown equivalent' "$out/equivalence.md" || fail "no verdict in equivalence.md"
grep -q '"equivalent": false' "$out/equivalence.json" || fail "equivalence.json: no verdict"
grep -q '"diff": 0.0' "$out/equivalence.json" || fail "the same binary twice did not give the same missions"
cmp <(cut -d, -f1-11 "$out/base/runs.csv") <(cut -d, -f1-11 "$out/new/runs.csv") ||
  fail "the same binary gave different missions"
# Other settings: refused.
"$ctxsar" experiment --runs 2 --duration 20 --jobs 2 --out "$out/short" > "$out/short.log" 2>&1 ||
  fail "the short experiment failed: $(tail -3 "$out/short.log")"
code=0
"$ctxsar" experiment equivalence "$out/base" "$out/short" > "$out/bad.log" 2>&1 || code=$?
[ $code -eq 2 ] || fail "experiments of other settings: exit $code, expected 2"
grep -q 'differ in duration' "$out/bad.log" || fail "the refusal does not say what differs: $(cat "$out/bad.log")"
code=0
scripts/equivalence > /dev/null 2>&1 || code=$?
[ $code -eq 2 ] || fail "no BASE_REV: exit $code, expected 2"
rm -rf "$out" "$out.log"
echo "scripts/equivalence: outputs and exit codes as documented"
