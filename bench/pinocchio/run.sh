#!/usr/bin/env bash
# The peer benchmark: mmgen's emitted crates against Pinocchio's C++ RNEA, CRBA and ABA on the
# same 1000 states per robot, for every robot of robots/ (or those named:
# `run.sh ur5_ridgeback scara_lift`), on the baseline target (C++ -O3, Rust's default) and
# native (-O3 -march=native, -C target-cpu=native). Per robot: the cross-check (the first
# state's torques, mass matrix and forward dynamics agree to 1e-9, else exit 1), then ns per
# call and Pinocchio/mmgen; at the end one summary table over the robots.
#
# Pinocchio's model of each robot is built by the harness from the kinematic tree mmgen writes
# from the parsed description (tests/examples/kinematic_tree.rs): one piece of code for DH
# and URDF robots alike. Installs Pinocchio from PyPI (`pin`, which ships its C++ headers;
# `cmeel-eigen` adds Eigen's) into a virtual environment under the target directory. Needs
# python3 with venv, pip and g++. Cargo's parallelism follows CARGO_BUILD_JOBS. Not part of
# .ci/run (README: "Peer benchmark").
set -euo pipefail
cd "$(dirname "$0")/../.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
work="$target/peer-bench"
mkdir -p "$work"
if [ ! -x "$work/venv/bin/python" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install --quiet pin cmeel-eigen
fi
prefix="$(ls -d "$work"/venv/lib/python3*/site-packages/cmeel.prefix)"
if [ $# -gt 0 ]; then
  robots=("$@")
else
  robots=()
  for f in robots/*.toml; do robots+=("$(basename "$f" .toml)"); done
fi
for robot in "${robots[@]}"; do
  [ -f "robots/$robot.toml" ] || { echo "error: no robots/$robot.toml" >&2; exit 2; }
done

flags() {
  if [ "$1" = native ]; then cxx_flags="-O3 -march=native"; rust_flags="-C target-cpu=native"; else cxx_flags="-O3"; rust_flags=""; fi
}
# Pinocchio's own interface definitions (its CMake config), without
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: Pinocchio is header-only here, every algorithm
# compiled with these flags rather than run from the library as the packager built it (a
# Model built by the library crashes a -march=native build: another layout).
defs="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
for flavour in baseline native; do
  flags "$flavour"
  harness="$work/harness-$flavour"
  # One harness per flavour, for every robot; rebuilt when the source changes.
  if [ ! "$harness" -nt bench/pinocchio/harness.cpp ]; then
    echo "building the harness ($flavour: g++ $cxx_flags) ..." >&2
    g++ -std=c++17 $cxx_flags -DNDEBUG $defs -I"$prefix/include" -I"$prefix/include/eigen3" \
      bench/pinocchio/harness.cpp -o "$harness" \
      2> "$work/build-$flavour.log" || { cat "$work/build-$flavour.log" >&2; exit 1; }
  fi
  RUSTFLAGS="$rust_flags" CARGO_TARGET_DIR="$work/cargo-$flavour" \
    cargo build --quiet --release -p mmgen-tests --example peer --example kinematic_tree
done

summary="$work/summary.tsv"
: > "$summary"
for robot in "${robots[@]}"; do
  echo "== $robot"
  tree="$work/$robot.tree"
  "$work/cargo-baseline/release/examples/kinematic_tree" "robots/$robot.toml" "$tree"
  for flavour in baseline native; do
    flags "$flavour"
    echo " -- $flavour (C++ $cxx_flags; Rust ${rust_flags:-default target})"
    "$work/cargo-$flavour/release/examples/peer" "$robot" "$work/$robot.csv" > "$work/$robot-mmgen-$flavour.txt"
    "$work/harness-$flavour" "$tree" "$work/$robot.csv" > "$work/$robot-pinocchio-$flavour.txt"
    python3 bench/pinocchio/compare.py "$robot" "$flavour" "$work/$robot-mmgen-$flavour.txt" \
      "$work/$robot-pinocchio-$flavour.txt" "$summary"
  done
done
echo "== summary (ns per call, medians of 15 rounds over 1000 states; ratio = Pinocchio/mmgen)"
python3 bench/pinocchio/compare.py --summary "$summary"
