#!/usr/bin/env bash
# Starts the real debugger under Xvfb, clicks a pixel of the render with xdotool, steps the
# timeline, and saves a screenshot. Needs: xvfb xauth xdotool imagemagick (Debian packages).
#   scripts/screenshot.sh [OUT.png] [SCENE]
set -euo pipefail
out=${1:-docs/images/app.png}
scene=${2:-scenes/mirror-glass.json}
cd "$(dirname "$0")/.."
for tool in xvfb-run xdotool import; do
  command -v "$tool" >/dev/null || { echo "missing $tool: apt-get install -y xvfb xauth xdotool imagemagick" >&2; exit 1; }
done
cargo build --release -q
bin=$PWD/target/release/rayscope
export out scene bin
xvfb-run -a -s "-screen 0 1400x860x24" bash -c '
  "$bin" app "$scene" & pid=$!
  for _ in $(seq 50); do wid=$(xdotool search --name "^rayscope$" 2>/dev/null | head -n1) && [ -n "$wid" ] && break; sleep 0.2; done
  [ -n "${wid:-}" ] || { echo "the window did not appear" >&2; kill $pid; exit 1; }
  sleep 2
  # The render sits left of centre: click the glass sphere, then step back three events.
  xdotool windowactivate --sync "$wid" 2>/dev/null || xdotool windowfocus "$wid" 2>/dev/null || true
  xdotool mousemove --window "$wid" 552 262 click 1
  sleep 1
  xdotool key Left Left Left
  sleep 1
  import -window root "$out"
  kill $pid
'
echo "wrote $out"
