#!/usr/bin/env bash
# `ctxsar experiment --worlds generated` through the real binary (docs/experiments.md, "Many
# worlds"): the worlds are generated once and both systems of a pair run on the same one; an
# experiment killed with SIGKILL in the middle of its missions resumes to the same runs.csv,
# every column but wall_s, as an uninterrupted run; and the GNU parallel recipe of "Across the
# cores of one machine" (two shards under parallel, then merge) gives that runs.csv too.
#   experiment_worlds.sh CTXSAR WORKDIR OUT
set -euo pipefail
ctxsar=$1
cd "$2"
out=$3
rm -rf "$out"
mkdir -p "$out"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
common=(experiment --worlds generated --pairs-per-world 2 --runs 4 --duration 120)
without_wall() { cut -d, -f1-11 "$1"; }  # runs.csv's 12th column is the mission's wall_s
finished() { find "$1/runs" -name summary.json 2>/dev/null | wc -l; }

# 1. The reference, uninterrupted: 2 worlds (seeds 1 and 2), 2 pairs on each.
"$ctxsar" "${common[@]}" --jobs 2 --out "$out/ref" 2> "$out/ref.log" || fail "reference run: $(tail -3 "$out/ref.log")"
[ "$(ls "$out/ref/worlds")" = "$(printf 'world-1\nworld-2')" ] || fail "worlds: $(ls "$out/ref/worlds")"
[ "$(wc -l < "$out/ref/runs.csv")" -eq 9 ] || fail "runs.csv has $(wc -l < "$out/ref/runs.csv") lines, expected 9"
for system in context context_free; do
  grep -q "\"world\": \"$out/ref/worlds/world-2\"" "$out/ref/runs/$system/seed-3/summary.json" ||
    fail "$system seed 3 did not run on world-2"
done
grep -q '^## Worlds' "$out/ref/report.md" || fail "report.md has no Worlds section"
[ -f "$out/ref/fig_worlds.png" ] || fail "no fig_worlds.png"

# 2. SIGKILL once a mission has finished, while others run; the missions die with it; resume.
"$ctxsar" "${common[@]}" --jobs 2 --out "$out/killed" 2> "$out/killed.log" &
pid=$!
for _ in $(seq 1 1200); do
  [ "$(finished "$out/killed")" -ge 1 ] && break
  sleep 0.025
done
kill -KILL "$pid"
wait "$pid" 2> /dev/null || true
done_before=$(finished "$out/killed")
[ "$done_before" -ge 1 ] && [ "$done_before" -lt 8 ] || fail "$done_before of 8 missions had finished when the experiment was killed"
sleep 0.5
if pgrep -f -- "--out $out/killed/runs" > /dev/null; then
  fail "a mission outlived the experiment killed with SIGKILL"
fi
"$ctxsar" "${common[@]}" --jobs 2 --out "$out/killed" 2> "$out/resume.log" || fail "resume: $(tail -3 "$out/resume.log")"
grep -q "($done_before already done before)" "$out/resume.log" || fail "resume: $(tail -1 "$out/resume.log")"
diff <(without_wall "$out/ref/runs.csv") <(without_wall "$out/killed/runs.csv") > "$out/killed.diff" ||
  fail "the resumed runs.csv differs from the uninterrupted one: $(cat "$out/killed.diff")"

# 3. docs/experiments.md's GNU parallel recipe: two shards at once, then merge.
command -v parallel > /dev/null || fail "GNU parallel is missing (deps/debian-packages.txt lists it)"
parallel --will-cite -j 2 "$ctxsar" "${common[@]}" --jobs 1 --shard {}/2 --out "$out/shards/{}" \
  '2>' "$out/shard-{}.log" ::: 1 2 || fail "a shard under parallel failed: $(cat "$out"/shard-*.log | tail -5)"
"$ctxsar" experiment merge "$out/shards/1" "$out/shards/2" --out "$out/merged" 2> "$out/merge.log" ||
  fail "merge: $(tail -3 "$out/merge.log")"
diff <(without_wall "$out/ref/runs.csv") <(without_wall "$out/merged/runs.csv") > "$out/merged.diff" ||
  fail "the merged shards' runs.csv differs from one run: $(cat "$out/merged.diff")"
rm -rf "$out"
echo "generated worlds, SIGKILL and resume, GNU parallel shards and merge: all equal"
