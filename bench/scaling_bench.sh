#!/usr/bin/env bash
# Cost of one stage step against the object count (issue 12 §3): for each N, copies of
# MESH at full size on a jittered k × k × k grid in a box, k the smallest with k³ ≥ N + 1,
# every cell filled but the centre one (k³ − 1 objects: the same free share at every size;
# built without the solver, bench/stage_bench.cpp), then one growth iteration of every
# object, one local growth step (one object active), one insertion by relaxation (the
# median of REPEAT runs) and one hole-filling round.
#   bench/scaling_bench.sh [BUILD_DIR] [N ...]      (default build, N = 100 300 1000)
# Environment: MESH (default data/cgal/bunny00.off of the main checkout, else data/scenes/sphere.off),
# THREADS (default 1), ONLY (growth|local|relaxation|fill|fill-alone: one step only), OUT (default out/bench/scaling),
# REPEAT (default 9: insertions by relaxation timed per N, seeds 1..REPEAT; the median is printed),
# POOL (auto: the hole pool where the pipeline takes it, past 1,000 objects; always: at every size).
# Prints a markdown table: CPU seconds per step (wall time on a shared machine measures the neighbours) and the ratio to the first N.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(100 300 1000)
bench=$build/bin/ipack_stage_bench
[ -x "$bench" ] || { echo "scaling_bench: $bench not built (cmake --build build --target ipack_stage_bench)" >&2; exit 2; }
mesh=${MESH:-/work/main/data/cgal/bunny00.off}
[ -f "$mesh" ] || mesh=$root/data/scenes/sphere.off
out=${OUT:-$root/out/bench/scaling}
mkdir -p "$out"
only=()
[ -n "${ONLY:-}" ] && only=(--only "$ONLY")
for n in "${counts[@]}"; do
  echo "scaling_bench: N=$n" >&2
  /usr/bin/time -f '%M' -o "$out/rss_$n.txt" "$bench" "$mesh" "$n" --threads "${THREADS:-1}"  --repeat "${REPEAT:-9}" --pool "${POOL:-auto}" "${only[@]}" > "$out/n$n.txt"
done
echo "$(git -C "$root" rev-parse --short HEAD), $(date -u '+%Y-%m-%d %H:%M UTC'), mesh $mesh, threads ${THREADS:-1}"
echo
python3 - "$out" "${counts[@]}" <<'PY'
import sys
out, counts = sys.argv[1], sys.argv[2:]
rows = {}
for n in counts:
    for line in open(f"{out}/n{n}.txt"):
        f = line.split()
        kv = dict(zip(f[1::2], f[2::2]))
        rows.setdefault(f[0], {})[n] = kv
def cell(step, n, key="cpu"):
    kv = rows.get(step, {}).get(n)
    return float(kv[key]) if kv and key in kv else None
steps = [("growth", "growth iteration, all objects"), ("local", "local growth step (1 active)"),
         ("relaxation", "insertion by relaxation (1 attempt)"), ("fill", "hole-filling round"),
         ("fill-alone", "hole-filling round without its compaction")]
# The objects laid out (k³ − 1 for the smallest k³ ≥ N + 1), as the bench printed them.
actual = {n: next((kv for kv in (rows[s].get(n) for s in rows) if kv and "n" in kv), {}).get("n", n) for n in counts}
pooled = [n for n in counts if rows.get("relaxation", {}).get(n, {}).get("pool_probes", "0") != "0"]
if pooled:
    print("Hole search through the hole pool (hole_pool.h) at N = " + ", ".join(pooled) +
          ": its time is the pool's top read; the insertion's includes the pool's update after it.\n")
print("| step | " + " | ".join(f"N = {n} ({actual[n]} laid out)" for n in counts) + " | ratio " + "/".join(counts[1:] + [""]).rstrip("/") + " vs " + counts[0] + " |")
print("|---|" + "---|" * (len(counts) + 1))
for step, name in steps:
    if step not in rows: continue
    vals = [cell(step, n) for n in counts]
    base = vals[0]
    ratios = " / ".join(f"{v / base:.1f}" if v is not None and base else "-" for v in vals[1:])
    print(f"| {name} | " + " | ".join(f"{v:.3f} s" if v is not None else "-" for v in vals) + f" | {ratios} |")
    if step in ("growth", "local"):
        for part in ("samples", "tets", "cat", "nlp", "guard"):
            vals = [cell(step, n, part) for n in counts]
            print(f"| &nbsp; {part} | " + " | ".join(f"{v:.3f}" if v is not None else "-" for v in vals) + " | |")
    if step == "relaxation" and cell(step, counts[0], "hole_search_cpu") is not None:
        vals = [cell(step, n, "hole_search_cpu") for n in counts]
        print(f"| &nbsp; its hole search alone | " + " | ".join(f"{v:.4f} s" for v in vals) +
              " | " + " / ".join(f"{v / vals[0]:.1f}" if vals[0] else "-" for v in vals[1:]) + " |")
    if step == "relaxation" and cell(step, counts[0], "inner_probe_us") is not None:
        vals = [cell(step, n, "inner_probe_us") for n in counts]
        print(f"| &nbsp; one exact free-space distance away from the walls | " + " | ".join(f"{v:.1f} µs" for v in vals) +
              " | " + " / ".join(f"{v / vals[0]:.1f}" for v in vals[1:]) + " |")
    if step == "relaxation" and pooled:
        probes = [rows[step][n].get("pool_probes", "0") for n in counts]
        measured = [rows[step][n].get("pool_measured", "0") for n in counts]
        build = [rows[step][n].get("pool_build_seconds", "0") for n in counts]
        print(f"| &nbsp; pool: probes / measured again per insertion / built in (s, once per turn) | " +
              " | ".join(f"{p} / {m} / {b}" for p, m, b in zip(probes, measured, build)) + " | |")
    if step in ("relaxation", "fill", "fill-alone"):
        moved = [rows[step][n].get("moved", "-") for n in counts]
        ins = [rows[step][n].get("inserted", "-") for n in counts]
        print(f"| &nbsp; inserted / objects moved | " + " | ".join(f"{i} / {m}" for i, m in zip(ins, moved)) + " | |")
PY
