#!/usr/bin/env bash
# One FE mesh cycle at 2000 rpm before issue 13 (commit ad47f26: the bench of that day, 300
# plain RK4 steps of 5 us) and now (a commit, default HEAD: ten cycles as a run steps them,
# `integrate_cycles`, the `run's stepping` bench), timed alternately in short rounds so that
# both builds see the same phases of this machine, whose speed switches between two levels
# about 1.6x apart for tenths of a second to seconds (README, Speed). Prints each build's
# fastest, 10th-percentile and median round and their ratios. Release, solver only; each
# build gets its own worktree and target directory under ${WORK:-/tmp/gearscope-cycle-ab}
# (about 3 minutes each the first time; `rm -rf` it and `git worktree prune` to clean up).
#
#   scripts/cycle_before_after.sh [COMMIT] [PAIRS]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
after="$(git -C "$repo" rev-parse --short "${1:-HEAD}")"
pairs="${2:-12}"
work="${WORK:-/tmp/gearscope-cycle-ab}"
before=ad47f26
mkdir -p "$work"

worktree() { # name commit
  local dir="$work/$1"
  if [ ! -d "$dir" ]; then
    git -C "$repo" worktree add --detach "$dir" "$2" >/dev/null
  else
    git -C "$dir" checkout --quiet --detach "$2"
  fi
  mkdir -p "$dir/examples"
  echo "$dir"
}

old="$(worktree before "$before")"
cat >"$old/examples/cycle_rounds.rs" <<'EOF'
// The bench of ad47f26: 300 plain RK4 steps of 5 us from the static start, FE model.
use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
use gearscope::compliance::{ComplianceSettings, FeMesh};
use gearscope::dynamics::{DynamicsOptions, GearTrain, InputDrive, Rk4};
use gearscope::Params;
use std::f64::consts::TAU;
fn main() {
    let params = Params::default();
    let model = FeMesh::new(&params, &ComplianceSettings::default()).unwrap();
    let speed = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(&model, &params, -TAU / 40.0, &StaticSettings::default(), None)
        .unwrap();
    let y0 = st.to_state(&params, speed);
    let input = InputDrive::ConstantSpeed { speed_rad_s: speed };
    let options = DynamicsOptions { input, ..DynamicsOptions::default() };
    let mut train = GearTrain::new(&model, &params, options).unwrap();
    let steps = 300;
    let dt = TAU / (speed * 20.0) / steps as f64;
    let mut rk = Rk4::new();
    let mut rounds = Vec::new();
    for _ in 0..10 {
        let t0 = std::time::Instant::now();
        for _ in 0..10 {
            let mut y = y0;
            for i in 0..steps {
                rk.step(&mut train, i as f64 * dt, dt, &mut y).unwrap();
            }
            std::hint::black_box(y);
        }
        rounds.push(format!("{:.4}", t0.elapsed().as_secs_f64() * 1e3 / 10.0));
    }
    println!("{}", rounds.join(" "));
}
EOF

new="$(worktree after "$after")"
cat >"$new/examples/cycle_rounds.rs" <<'EOF'
// The `run's stepping` bench: ten cycles of integrate_cycles from the run's start state.
use gearscope::analysis::steady_state::{integrate_cycles, start_state, RunSettings};
use gearscope::compliance::{ComplianceSettings, FeMesh};
use gearscope::Params;
use std::f64::consts::TAU;
fn main() {
    let params = Params::default();
    let fe = FeMesh::new(&params, &ComplianceSettings::default()).unwrap();
    let settings = RunSettings::default();
    let y0 = start_state(&fe, &params, &settings, settings.rpm * TAU / 60.0).unwrap();
    let mut rounds = Vec::new();
    for _ in 0..10 {
        let t0 = std::time::Instant::now();
        for _ in 0..8 {
            std::hint::black_box(integrate_cycles(&fe, &params, &settings, y0, 10).unwrap());
        }
        rounds.push(format!("{:.4}", t0.elapsed().as_secs_f64() * 1e3 / 80.0));
    }
    println!("{}", rounds.join(" "));
}
EOF

for dir in "$old" "$new"; do
  (cd "$dir" && CARGO_TARGET_DIR="$dir/target" \
    cargo build --quiet --release --no-default-features --example cycle_rounds)
done
# Each build keeps its own table cache (the cache format may differ between them).
log="$work/rounds.txt"
: >"$log"
for _ in $(seq 1 "$pairs"); do
  echo "before $(GEARSCOPE_CACHE_DIR="$work/cache-before" "$old/target/release/examples/cycle_rounds")" >>"$log"
  echo "after $(GEARSCOPE_CACHE_DIR="$work/cache-after" "$new/target/release/examples/cycle_rounds")" >>"$log"
done
python3 - "$log" "$before" "$after" <<'EOF'
import statistics, sys
rounds = {"before": [], "after": []}
for line in open(sys.argv[1]):
    name, *values = line.split()
    rounds[name] += [float(v) for v in values]
stats = {}
for name, v in rounds.items():
    v.sort()
    stats[name] = (v[0], v[len(v) // 10], statistics.median(v))
    print(f"{name:6} ({sys.argv[2] if name == 'before' else sys.argv[3]}): "
          f"ms per mesh cycle, fastest {v[0]:.3f}, p10 {v[len(v) // 10]:.3f}, "
          f"median {statistics.median(v):.3f} ({len(v)} rounds)")
b, a = stats["before"], stats["after"]
print(f"ratio: fastest {b[0] / a[0]:.2f}, p10 {b[1] / a[1]:.2f}, median {b[2] / a[2]:.2f}")
EOF
