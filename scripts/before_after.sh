#!/usr/bin/env bash
# Two builds of gearscope side by side: whether they give the same results byte for byte, and
# their speed measured alternately, so that both meet the same phases of a machine whose speed
# drifts (this project's 2-core machine switches between two speeds about 1.6x apart).
#
#   scripts/before_after.sh BEFORE [AFTER] [ROUNDS]
#
# BEFORE and AFTER are commits (AFTER defaults to HEAD). For each, in its own worktree under
# ${WORK:-/tmp/gearscope-before-after} (release, solver only; each with its own build folder,
# since cargo would otherwise take one tree's compiled library for the other's):
# 1. the paper's static analysis, the 2000 rpm run and the paper sweep (641 speeds) as CSV,
#    compared with `cmp`: identical files are identical results;
# 2. ROUNDS (default 3) alternating rounds of the criterion bench of ten FE mesh cycles at
#    2000 rpm as a run steps them, and of the paper sweep's wall time.
# `rm -rf` the folder and `git worktree prune` to clean up.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
before="$(git -C "$repo" rev-parse --short "${1:?usage: before_after.sh BEFORE [AFTER] [ROUNDS]}")"
after="$(git -C "$repo" rev-parse --short "${2:-HEAD}")"
rounds="${3:-3}"
work="${WORK:-/tmp/gearscope-before-after}"
mkdir -p "$work"
export GEARSCOPE_CACHE_DIR="$work/cache"

worktree() { # name commit
  local dir="$work/$1"
  if [ ! -d "$dir" ]; then
    git -C "$repo" worktree add --detach "$dir" "$2" >/dev/null
  else
    git -C "$dir" checkout --quiet --detach "$2"
  fi
  echo "$dir"
}

in_tree() { # dir command...: cargo in that tree, with its own target and build folders
  local dir="$1"; shift
  (cd "$dir" && CARGO_TARGET_DIR="$dir/target" CARGO_BUILD_BUILD_DIR="$dir/target/build" "$@")
}

build() { # dir
  in_tree "$1" cargo build -q --release --no-default-features --bin gearscope
  in_tree "$1" cargo bench -q --no-default-features --no-run --bench dynamics >/dev/null 2>&1
}

outputs() { # dir
  local bin="$1/target/release/gearscope" out="$1/out"
  mkdir -p "$out"
  "$bin" static --csv "$out/static.csv" >/dev/null
  "$bin" run --rpm 2000 --csv "$out/run_2000rpm.csv" >/dev/null
  "$bin" sweep --csv "$out/sweep.csv" >/dev/null 2>&1
}

cycle_bench() { # dir: criterion's mean for ten cycles
  in_tree "$1" cargo bench -q --no-default-features --bench dynamics -- \
    "ten mesh cycles at 2000 rpm, FE model, the run's stepping" 2>/dev/null \
    | awk '/time:/ { gsub(/\[|\]/, ""); print $4, $5; exit }'
}

sweep_time() { # dir: wall seconds of the paper sweep
  local t0 t1
  t0=$(date +%s.%N)
  "$1/target/release/gearscope" sweep --csv "$work/scratch.csv" >/dev/null 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}

old="$(worktree before "$before")"
new="$(worktree after "$after")"
echo "== building $before and $after"
build "$old"
build "$new"

echo "== results"
outputs "$old"
outputs "$new"
for f in static.csv run_2000rpm.csv sweep.csv; do
  if cmp -s "$old/out/$f" "$new/out/$f"; then
    echo "$f: identical ($(wc -l <"$new/out/$f") lines)"
  else
    echo "$f: DIFFERENT"; cmp "$old/out/$f" "$new/out/$f" || true
  fi
done

echo "== speed, $rounds alternating rounds (ten FE mesh cycles at 2000 rpm, criterion mean; paper sweep wall)"
for i in $(seq "$rounds"); do
  echo "round $i: $before cycles $(cycle_bench "$old"), sweep $(sweep_time "$old") s;" \
    "$after cycles $(cycle_bench "$new"), sweep $(sweep_time "$new") s"
done
