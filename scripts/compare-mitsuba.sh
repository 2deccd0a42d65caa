#!/usr/bin/env bash
# Rays per second of rayscope against Mitsuba 3 on the same 486 spheres (scenes/rtiow-final.json).
#
# Optional and outside CI: nothing in .ci/run or `cargo test` calls it. Only when you run it,
# it makes a Python virtual environment (default target/mitsuba-venv, ignored by git) and
# installs Mitsuba from PyPI into it (pinned below), and, for Mitsuba's llvm_ad_rgb variant,
# tries Debian's libllvm19 with apt-get (as root) and points DRJIT_LIBLLVM_PATH at it; without
# libLLVM that variant is skipped with a message and scalar_rgb still runs.
#
# What it measures (scripts/compare-mitsuba.py has the details):
# - Mitsuba renders the scene's camera (thin lens) and spheres with its `direct` integrator,
#   one emitter sample and no BSDF sample, lit by a point light where the scene's sun is (no
#   constant emitter for the sky: direct light from the point light only). Its rays are
#   width x height x spp x (1 + hit fraction): a camera ray per sample, a shadow ray per hit.
#   The hit fraction is rayscope's own count at max depth 0 (camera rays + one shadow ray per
#   hit, the same rays); Mitsuba's ray_intersect on a coarse grid is printed as a cross-check.
# - rayscope runs `rayscope bench --accel bvh,wide` on the scene as it is (Whitted, max depth 5)
#   and on a copy at max depth 0 (the same rays as Mitsuba's), in the same run, alternated with
#   the Mitsuba measurements round by round.
# - Mitsuba: each variant on 1 thread and on all threads, one warm-up render and the median of
#   --runs timed renders (mi.render, dr.eval, dr.sync_thread), each in its own process.
# - The table: Mrays/s and rayscope wide / this for each row (medians; the machine's cores may
#   be shared with other work, so run it on a quiet machine for figures to quote).
# Mitsuba's image goes to /tmp/mitsuba-rtiow.png (--image) to check that the camera matches
#   rayscope render scenes/rtiow-final.json -o /tmp/rayscope-rtiow.png --width 512
set -euo pipefail

MITSUBA_VERSION=3.9.1   # the version this script was written and run with (drjit 1.5.0 with it)

usage() {
    cat <<EOF
Usage: scripts/compare-mitsuba.sh [OPTIONS]

Renders scenes/rtiow-final.json (486 spheres) with Mitsuba $MITSUBA_VERSION's direct integrator
(scalar_rgb, and llvm_ad_rgb when libLLVM is found) and with rayscope bench --accel bvh,wide,
and prints Mrays/s and the ratio rayscope(wide)/Mitsuba as a Markdown table. Optional, not CI:
it installs Mitsuba from PyPI into a virtual environment the first time it runs.

Options (passed to scripts/compare-mitsuba.py):
  --width W          image width (default 1024)
  --height H         image height (default 576)
  --runs N           timed runs per measurement, the median is reported (default 3)
  --rounds R         rounds alternating rayscope and Mitsuba (default 2)
  --spp S            samples per pixel (default: the scene's, 4)
  --variants LIST    Mitsuba variants (default scalar_rgb,llvm_ad_rgb)
  --image FILE       Mitsuba's scalar_rgb render as PNG (default /tmp/mitsuba-rtiow.png)
  --scene FILE       the scene (default scenes/rtiow-final.json; spheres and point lights only)
  --timeout SECONDS  for one Mitsuba measurement, which is retried once on a hang (default 600)
  -h, --help         this text

Environment:
  RAYSCOPE             rayscope binary (default target/release/rayscope in the repository)
  MITSUBA_VENV         virtual environment (default target/mitsuba-venv in the repository)
  PYTHON               Python that makes the venv (default python3; Mitsuba's wheels need 3.8+)
  DRJIT_LIBLLVM_PATH   libLLVM for llvm_ad_rgb (default: Debian's libLLVM-19.so if present)
  MITSUBA_NO_APT=1     do not try apt-get install libllvm19

Example: scripts/compare-mitsuba.sh --width 512 --height 288 --runs 3
EOF
}

for arg in "$@"; do
    case "$arg" in
        -h|--help) usage; exit 0 ;;
    esac
done

repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
venv=${MITSUBA_VENV:-$repo/target/mitsuba-venv}
export RAYSCOPE=${RAYSCOPE:-$repo/target/release/rayscope}
if [[ ! -x "$RAYSCOPE" ]]; then
    echo "compare-mitsuba: no rayscope binary at $RAYSCOPE (cargo build --release, or set RAYSCOPE)" >&2
    exit 1
fi

# The virtual environment with the pinned Mitsuba.
if [[ ! -x "$venv/bin/python" ]]; then
    echo "compare-mitsuba: making the virtual environment $venv"
    "${PYTHON:-python3}" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import mitsuba, sys; sys.exit(mitsuba.__version__ != '$MITSUBA_VERSION')" 2>/dev/null; then
    echo "compare-mitsuba: pip install mitsuba==$MITSUBA_VERSION into $venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "mitsuba==$MITSUBA_VERSION"
fi

# libLLVM for the llvm variant: Debian's libllvm19, installed if missing and we may.
find_llvm() {
    local f
    for f in /usr/lib/x86_64-linux-gnu/libLLVM-19.so /usr/lib/x86_64-linux-gnu/libLLVM.so.19* \
             /usr/lib/*-linux-gnu/libLLVM-19.so /usr/lib/*-linux-gnu/libLLVM.so.19*; do
        [[ -e "$f" ]] && { echo "$f"; return 0; }
    done
    return 1
}
if [[ -z "${DRJIT_LIBLLVM_PATH:-}" ]]; then
    if ! llvm=$(find_llvm) && [[ "${MITSUBA_NO_APT:-}" != 1 ]] && command -v apt-get >/dev/null \
        && [[ $(id -u) == 0 ]]; then
        echo "compare-mitsuba: apt-get install libllvm19 (for Mitsuba's llvm_ad_rgb variant)"
        if ! apt-get install -y -q libllvm19 >/dev/null 2>&1; then
            apt-get update -q >/dev/null 2>&1 && apt-get install -y -q libllvm19 >/dev/null 2>&1 \
                || echo "compare-mitsuba: could not install libllvm19"
        fi
        llvm=$(find_llvm) || true
    fi
    if [[ -n "${llvm:-}" ]]; then
        export DRJIT_LIBLLVM_PATH=$llvm
        echo "compare-mitsuba: DRJIT_LIBLLVM_PATH=$DRJIT_LIBLLVM_PATH"
    else
        echo "compare-mitsuba: no libLLVM found (Debian: apt-get install libllvm19); llvm_ad_rgb will be skipped"
    fi
fi

exec "$venv/bin/python" "$repo/scripts/compare-mitsuba.py" "$@"
