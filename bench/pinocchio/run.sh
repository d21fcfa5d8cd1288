#!/usr/bin/env bash
# The peer benchmark: mmgen's emitted ur5_ridgeback against Pinocchio's C++ RNEA, CRBA and ABA on
# the same 1000 states, in one run, on the baseline target and with -march=native /
# -C target-cpu=native. Installs Pinocchio from PyPI (`pin`, which ships its C++ headers and
# libraries; `cmeel-eigen` and `cmeel-urdfdom-headers` add the Eigen and urdfdom headers it needs) into a virtual environment under the target
# directory. Needs python3 with venv, pip and g++. Not part of .ci/run (README: "Peer benchmark").
set -euo pipefail
cd "$(dirname "$0")/../.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
work="$target/peer-bench"
mkdir -p "$work"
if [ ! -x "$work/venv/bin/python" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install --quiet pin cmeel-eigen cmeel-urdfdom-headers
fi
prefix="$(ls -d "$work"/venv/lib/python3*/site-packages/cmeel.prefix)"
urdf="$PWD/robots/urdf/ur5_robot.urdf"
for flavour in baseline native; do
  if [ "$flavour" = native ]; then cxx_flags="-O3 -march=native"; rust_flags="-C target-cpu=native"; else cxx_flags="-O3"; rust_flags=""; fi
  # Pinocchio's own interface definitions (its CMake config), without
  # PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: Pinocchio is header-only here, every algorithm
  # compiled with these flags rather than run from the library as the packager built it; the
  # URDF is read by urdfdom (no Eigen types cross into a library).
  defs="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 "
  g++ -std=c++17 $cxx_flags -DNDEBUG $defs -I"$prefix/include" -I"$prefix/include/eigen3" -I"$prefix/include/urdfdom_headers" -I"$prefix/include/urdfdom" \
    bench/pinocchio/harness.cpp -o "$work/harness-$flavour" \
    -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lurdfdom_model \
    2> "$work/build-$flavour.log" || { cat "$work/build-$flavour.log" >&2; exit 1; }
  RUSTFLAGS="$rust_flags" CARGO_TARGET_DIR="$work/cargo-$flavour" \
    cargo run --quiet --release -p mmgen-tests --example peer -- ur5_ridgeback "$work/states.csv" > "$work/mmgen-$flavour.txt"
  "$work/harness-$flavour" "$urdf" "$work/states.csv" > "$work/pinocchio-$flavour.txt"
  echo "== $flavour (C++ $cxx_flags; Rust ${rust_flags:-default target})"
  python3 bench/pinocchio/compare.py "$work/mmgen-$flavour.txt" "$work/pinocchio-$flavour.txt"
done
