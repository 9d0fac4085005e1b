#!/usr/bin/env bash
# End-to-end check of the real app: starts `diaco` under Xvfb, waits for its window, clicks
# Run, takes a screenshot and checks that it is not blank; then opens the Robot tab (Ctrl+3),
# picks the steering preset, starts Simulate (Ctrl+Enter), plays the walk back (Space) and
# takes a second screenshot (OUT-robot.png), which must show the plots.
# Usage: scripts/gui-smoke.sh [BINARY] [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
binary=${1:-target/debug/diaco}
shot=${2:-target/gui-smoke.png}
robot_shot=${shot%.png}-robot.png
display=:${DIACO_SMOKE_DISPLAY:-97}
work=$(mktemp -d)
cleanup() {
  [ -n "${app_pid:-}" ] && kill "$app_pid" 2>/dev/null || true
  [ -n "${xvfb_pid:-}" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 50); do xdpyinfo -display "$display" >/dev/null 2>&1 && break; sleep 0.1; done

# A fresh home, so settings and autosave of the person running this are left alone.
HOME="$work" XDG_DATA_HOME="$work/data" XDG_CONFIG_HOME="$work/config" DISPLAY="$display" \
  "$binary" gui >"$work/app.log" 2>&1 &
app_pid=$!

window=""
for _ in $(seq 300); do
  window=$(DISPLAY="$display" xdotool search --name "DIACO Studio" 2>/dev/null | head -n1 || true)
  [ -n "$window" ] && break
  if ! kill -0 "$app_pid" 2>/dev/null; then
    echo "error: the app exited before showing a window:" >&2
    cat "$work/app.log" >&2
    exit 1
  fi
  sleep 0.1
done
if [ -z "$window" ]; then
  echo "error: no DIACO Studio window after 30 s" >&2
  cat "$work/app.log" >&2
  exit 1
fi
sleep 2
# The Run button sits in the planner panel on the left (see README, "The desktop app").
# Without a window manager the window sits at the origin, so window and screen coordinates agree.
# A slow click at X Y: egui sees the pointer arrive, press and release in separate frames.
click() {
  DISPLAY="$display" xdotool mousemove "$1" "$2"
  sleep 0.4
  DISPLAY="$display" xdotool mousedown 1
  sleep 0.2
  DISPLAY="$display" xdotool mouseup 1
}
# Fails, with the app's log, if the app is no longer running after "$1".
still_running() {
  if ! kill -0 "$app_pid" 2>/dev/null; then
    echo "error: the app died $1:" >&2
    cat "$work/app.log" >&2
    exit 1
  fi
}
click "${DIACO_RUN_X:-27}" "${DIACO_RUN_Y:-130}"
sleep 8
mkdir -p "$(dirname "$shot")"
DISPLAY="$display" xwd -root -silent | convert xwd:- "$shot"
colours=$(convert "$shot" -format %k info:)
if [ "$colours" -lt 1000 ]; then
  echo "error: the screenshot $shot has only $colours colours: the window looks blank or Run drew no heat map" >&2
  exit 1
fi
still_running "after Run was clicked"

# The Robot tab by keyboard; the steering preset button sits under the panel's heading.
DISPLAY="$display" xdotool windowfocus "$window" 2>/dev/null || true
DISPLAY="$display" xdotool key ctrl+3
sleep 1
click "${DIACO_STEERING_X:-127}" "${DIACO_STEERING_Y:-85}"
# The gait is checked in the background, then simulated in the background and played back.
sleep 3
DISPLAY="$display" xdotool key ctrl+Return
sleep "${DIACO_SIMULATE_S:-10}"
DISPLAY="$display" xdotool key space
sleep 2
DISPLAY="$display" xwd -root -silent | convert xwd:- "$robot_shot"
robot_colours=$(convert "$robot_shot" -format %k info:)
still_running "in the Robot tab"
# The plots' lines and legends in the right-hand column differ from a blank panel's grey.
plots=$(convert "$robot_shot" -crop 340x600+930+50 -format %k info:)
if [ "$robot_colours" -lt 500 ] || [ "$plots" -lt 50 ]; then
  echo "error: the Robot tab screenshot $robot_shot looks empty ($robot_colours colours, $plots in the plots)" >&2
  exit 1
fi
echo "gui smoke: window up, Run clicked, screenshot $shot has $colours colours; Robot tab simulated, $robot_shot has $robot_colours colours ($plots in the plots)"
