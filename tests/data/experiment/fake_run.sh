#!/bin/sh
# A stand-in for `ctxsar run` in the experiment's unit tests: reads --rules, --seed, --duration
# and --out like `ctxsar run` and writes a summary.json of the same shape, or misbehaves when the
# rule file's name asks it to: fail.pl exits 3 with a message on stderr, segv.pl dies by SIGSEGV,
# slow.pl sleeps (until killed), nosummary.pl exits 0 without a summary. A rule file that
# mentions highSpeed explores 400 m2 more (the sweep's ranking tests); --hazard-scale and --sim
# KEY=VALUE are recorded.
[ "$1" = run ] || { echo "fake_run: expected 'run', got '$1'" >&2; exit 2; }
shift
while [ $# -gt 0 ]; do
  case "$1" in
    --rules) rules="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --world) world="$2"; shift 2 ;;
    --hazard-scale) hazard="$2"; shift 2 ;;
    --sim) sim="${sim:+$sim, }\"${2%%=*}\": ${2#*=}"; shift 2 ;;
    *) echo "fake_run: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
echo "fake_run: seed $seed rules $rules" >&2
case "$(basename "$rules")" in
  fail.pl) echo "fake_run: the rule file does not load" >&2; exit 3 ;;
  segv.pl) kill -SEGV $$ ;;
  slow.pl) exec sleep 30 ;;
  nosummary.pl) exit 0 ;;
esac
area=$((1000 + seed * 37 % 200))
[ "$(basename "$rules")" = free.pl ] && area=$((800 + seed * 53 % 300))
grep -q highSpeed "$rules" && area=$((area + 400))
cat > "$out/summary.json" <<JSON
{"seed": $seed, "rules": "$rules", "world": "$world", "duration_s": $duration, "hazard_scale": ${hazard:-1}, "sim_options": {$sim}, "end_time_s": $duration,
 "explored_m2": {"300": $area}, "explored_final_m2": $area,
 "explored_timeline": [[0.0, 0.0], [300.0, $area]],
 "victims_detected": 1, "victims_photographed": $((seed % 3)), "victims_reported": $((seed % 3)),
 "photos_taken": 1, "time_to_live_s": $duration, "alive": true, "fate": "alive", "stalled": false,
 "stalls": 0, "distance_m": 12.5, "battery": 0.9, "cycles": 10, "failed_cycles": 0,
 "parameter_changes": 3, "wall_s": 0.01}
JSON
