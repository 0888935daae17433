# Shared helpers of the bench/*.sh scripts (sourced, not run).

# ipack binary from a path that is either the binary or a build directory.
resolve_ipack() {
  local arg=${1:-$root/build/bin/ipack}
  if [ -d "$arg" ]; then arg="$arg/bin/ipack"; fi
  if [ ! -x "$arg" ]; then
    echo "$(basename "$0"): no ipack binary at $arg (pass the binary or a build dir)" >&2
    exit 2
  fi
  (cd "$(dirname "$arg")" && echo "$(pwd)/$(basename "$arg")")
}

now() { date +%s.%N; }
elapsed() { awk -v s="$1" -v e="$(now)" 'BEGIN { printf "%.3f", e - s }'; }

# Median of the numbers on stdin, one per line (non-numbers ignored).
median() {
  # No number at all (grep exits 1) is a median of nan, not a failed pipeline under pipefail.
  { grep -E '^-?[0-9.eE+-]+$' || true; } | sort -g |
    awk '{a[NR]=$1} END { if (NR == 0) print "nan"; else print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2 }'
}

# Value of a dotted key path in a JSON file, e.g. json_get report.json counts.placed.
json_get() {
  python3 - "$1" "$2" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
for k in sys.argv[2].split('.'):
    v = v[int(k)] if isinstance(v, list) else v[k]
print(str(v).lower() if isinstance(v, bool) else v)
PY
}

# Exit code of `ipack validate` on a layout (0 certified, 1 violations, 2 bad input); the
# summary goes to the file named by $3.
validate_rc() {
  local rc=0
  "$1" validate "$2" > "$3" 2>&1 || rc=$?
  echo "$rc"
}
certified_word() { case $1 in 0) echo yes ;; 1) echo "NO (violations)" ;; *) echo "NO (validate exit $1)" ;; esac; }

# The source state a binary was (presumably) built from: the commit, plus a hash of any
# uncommitted diff in the source modules, so figures from a dirty tree stay traceable.
tree_state() {
  local c files
  c=$(git -C "$root" rev-parse --short HEAD)
  files=$(git -C "$root" diff --name-only HEAD -- geometry vdb engine apps CMakeLists.txt | wc -l)
  if [ "$files" = 0 ]; then
    echo "commit $c"
  else
    echo "commit $c + uncommitted changes to $files source files (diff sha1 $(git -C "$root" diff HEAD -- geometry vdb engine apps CMakeLists.txt | sha1sum | cut -c1-10))"
  fi
}
