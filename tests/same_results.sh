#!/usr/bin/env bash
# Checks that a change which moves code keeps every result: the JSON of
# every built-in map from two builds of evopath, equal in every field but
# the times.
#
#   tests/same_results.sh OLD_BINARY NEW_BINARY
#
# Fields that the new build adds on purpose are named in NEW_FIELDS
# (comma-separated keys, e.g. NEW_FIELDS=waypoints): they may be missing
# from the old build's output.
#
# For each built-in map: `compare --seeds 30` in the map's own settings,
# in continuous mode, with the turn smoothness and with --plain; `run` and
# `drive` for seeds 1..=30; `scenario`. Then a generated `suite` of each
# family. Any difference but a time prints the first differing field of
# each output and ends with status 1.
set -euo pipefail

if [ $# -ne 2 ]; then
    echo "usage: $0 OLD_BINARY NEW_BINARY" >&2
    exit 2
fi
old=$1
new=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

maps=(initial modified ztype patrol gates)
commands=()
for m in "${maps[@]}"; do
    commands+=("compare --map $m --seeds 30 --json")
    commands+=("compare --map $m --seeds 30 --json --mode continuous")
    commands+=("compare --map $m --seeds 30 --json --smoothness turn")
    commands+=("compare --map $m --seeds 30 --json --plain")
    commands+=("scenario --map $m --json")
    for s in $(seq 1 30); do
        commands+=("run --map $m --seed $s --json")
        commands+=("drive --map $m --seed $s --json")
    done
done
for f in paper mazes rooms; do
    commands+=("suite --family $f --maps 6 --seeds 2 --json --time-limit 0")
done

run_all() {
    local bin=$1 dir=$2
    mkdir -p "$dir"
    local i=0
    for c in "${commands[@]}"; do
        # Word splitting of $c is intended: each entry is one command line.
        # shellcheck disable=SC2086
        "$bin" $c >"$dir/$i.json" 2>"$dir/$i.err" || echo "exit $?" >>"$dir/$i.err"
        i=$((i + 1))
    done
}

run_all "$old" "$work/old" &
run_all "$new" "$work/new" &
wait

printf '%s\n' "${commands[@]}" >"$work/commands"
NEW_FIELDS="${NEW_FIELDS:-}" python3 - "$work" <<'PY'
import json, os, re, sys, pathlib
work = pathlib.Path(sys.argv[1])
new_fields = {k for k in os.environ.get("NEW_FIELDS", "").split(",") if k}
commands = (work / "commands").read_text().splitlines()
# Times and their units: any key that names a time or an elapsed span.
timed = re.compile(r"(^|_)(time|elapsed)(_|$)|_(us|ms|s)$")

def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if not timed.search(k)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v

def first_difference(a, b, at="$"):
    if type(a) is not type(b):
        return f"{at}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a and k in new_fields:
                continue
            if k not in a or k not in b:
                return f"{at}.{k}: only in {'new' if k in b else 'old'}"
            d = first_difference(a[k], b[k], f"{at}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{at}: {len(a)} items vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{at}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{at}: {a!r} vs {b!r}"

bad = 0
for i, c in enumerate(commands):
    outs = []
    for side in ("old", "new"):
        text = (work / side / f"{i}.json").read_text()
        err = (work / side / f"{i}.err").read_text().strip()
        try:
            outs.append((strip(json.loads(text)), err))
        except json.JSONDecodeError:
            outs.append((None, err or "no JSON"))
    (a, ea), (b, eb) = outs
    if a is None or b is None:
        if ea != eb:
            bad += 1
            print(f"DIFF {c}: errors differ: {ea!r} vs {eb!r}")
        continue
    d = first_difference(a, b)
    if d:
        bad += 1
        print(f"DIFF {c}: {d}")
print(f"{len(commands)} outputs compared, {bad} differ")
sys.exit(1 if bad else 0)
PY
