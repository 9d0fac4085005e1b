#!/usr/bin/env bash
# End-to-end check of the real app under Xvfb, as a new user without a desktop portal: starts
# `diaco`, clicks Run and checks the screenshot is not blank; exports the path through the
# in-app file dialog (File ▸ Export path…, then Save: the system dialog cannot open here, so
# the app's own opens) and checks the JSON; opens the Robot tab (Ctrl+3), picks the steering
# preset, exports the gait CSV through the same dialog and checks it; simulates
# (Ctrl+Enter), exports the simulation CSV, plays the walk back (Space) and takes a second
# screenshot (OUT-robot.png), which must show the plots. Under load as well as quiet: a quick
# stroke (17 cells in 0.2 s, fake pointer events) must paint every cell, and the app at rest
# after a run must use at most 5 % of a core over 10 s. Last, on the 512² maze with the heat
# map on, it reports the time from a press to the painted cell on screen.
# Usage: scripts/gui-smoke.sh [BINARY] [OUT.png]   (DIACO_PROBE: examples/pointer_probe)
set -euo pipefail
cd "$(dirname "$0")/.."
binary=$(realpath "${1:-target/debug/diaco}")
probe=$(realpath "${DIACO_PROBE:-target/debug/examples/pointer_probe}")
shot=$(realpath -m "${2:-target/gui-smoke.png}")
robot_shot=${shot%.png}-robot.png
display=:${DIACO_SMOKE_DISPLAY:-97}
work=$(mktemp -d)
exports="$work/exports"
mkdir -p "$exports"
cleanup() {
  [ -n "${app_pid:-}" ] && kill "$app_pid" 2>/dev/null || true
  [ -n "${xvfb_pid:-}" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# A display another server holds (or one still shutting down after an earlier run) is skipped.
while [ -e "/tmp/.X${display#:}-lock" ]; do display=":$((${display#:} + 1))"; done
# -noreset: by default the server resets whenever its last client leaves (each xdpyinfo or
# xdotool poll below), and a client that connects meanwhile is refused ("Failed to open
# connection to X server"): 9 of 300 connections in a loop on this machine, 0 with -noreset.
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp -noreset >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
# A loaded machine can take seconds to bring the server up: wait up to 30 s, and say so if not.
for _ in $(seq 300); do xdpyinfo -display "$display" >/dev/null 2>&1 && break; sleep 0.1; done
# The server that answers must be ours (not a leftover that is about to go).
if ! kill -0 "$xvfb_pid" 2>/dev/null || ! xdpyinfo -display "$display" >/dev/null 2>&1; then
  echo "gui smoke: Xvfb did not come up on $display within 30 s:" >&2
  cat "$work/xvfb.log" >&2
  exit 1
fi

# A fresh home, so settings and autosave of the person running this are left alone; the
# working folder is where the in-app dialog starts, so the exports land in $exports. No
# session bus: the system file dialog cannot open, as on a bare X server.
# Starts the app (on the map file "$1", if given) and waits for its window.
launch() {
  (cd "$exports" && exec env -u DBUS_SESSION_BUS_ADDRESS HOME="$work" XDG_DATA_HOME="$work/data" \
    XDG_CONFIG_HOME="$work/config" DISPLAY="$display" "$binary" gui "$@" >"$work/app.log" 2>&1) &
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
}
launch

# Without a window manager the window sits at the origin, so window and screen coordinates
# agree. The places clicked are those of the 1280×800 window (see docs/app.md).
# A slow click at X Y: egui sees the pointer arrive, press and release in separate frames.
click() {
  DISPLAY="$display" xdotool mousemove "$1" "$2"
  sleep 0.4
  DISPLAY="$display" xdotool mousedown 1
  sleep 0.2
  DISPLAY="$display" xdotool mouseup 1
  sleep 0.6
}
# Fails, with the app's log, if the app is no longer running after "$1".
still_running() {
  if ! kill -0 "$app_pid" 2>/dev/null; then
    echo "error: the app died $1:" >&2
    cat "$work/app.log" >&2
    exit 1
  fi
}
screenshot() {
  DISPLAY="$display" xwd -root -silent | convert xwd:- "$1"
}
# Waits up to 10 s for a file matching the glob "$1" and prints its name; fails naming "$2".
exported() {
  for _ in $(seq 100); do
    for file in $1; do
      [ -s "$file" ] && { echo "$file"; return 0; }
    done
    sleep 0.1
  done
  screenshot "${shot%.png}-failed.png"
  echo "error: no $2 was written through the in-app dialog (screen: ${shot%.png}-failed.png)" >&2
  cat "$work/app.log" >&2
  exit 1
}
# The in-app dialog's Save button (the dialog is centred in the window).
save_in_dialog() {
  sleep 1
  click "${DIACO_DIALOG_SAVE_X:-850}" "${DIACO_DIALOG_SAVE_Y:-600}"
}

# A quick stroke along the bottom row of the built-in map, cells 1 to 17 (32 px a cell at
# 1280×800), in 0.2 s: every cell must be painted however few frames the app draws meanwhile.
stroke=$(DISPLAY="$display" "$probe" stroke "${DIACO_STROKE_X0:-352}" "${DIACO_STROKE_Y:-728}" "${DIACO_STROKE_X1:-866}" 200 17)
case "$stroke" in
  *": 17 painted") ;;
  *) screenshot "${shot%.png}-failed.png"
     echo "error: $stroke (screen: ${shot%.png}-failed.png)" >&2; exit 1 ;;
esac
DISPLAY="$display" xdotool key ctrl+z
sleep 1

# The Run button sits in the planner panel on the left.
click "${DIACO_RUN_X:-27}" "${DIACO_RUN_Y:-130}"
sleep 8
mkdir -p "$(dirname "$shot")"
screenshot "$shot"
colours=$(convert "$shot" -format %k info:)
if [ "$colours" -lt 1000 ]; then
  echo "error: the screenshot $shot has only $colours colours: the window looks blank or Run drew no heat map" >&2
  exit 1
fi
still_running "after Run was clicked"

# At rest after the run: the app's own CPU time (utime + stime, /proc) over 10 idle seconds.
cpu_ticks() { awk '{print $14 + $15}' "/proc/$app_pid/stat"; }
idle_from=$(cpu_ticks)
sleep 10
idle_to=$(cpu_ticks)
idle_pct=$(awk -v t="$((idle_to - idle_from))" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.1f", 100 * t / (10 * hz) }')
if awk -v p="$idle_pct" 'BEGIN { exit !(p > 5) }'; then
  echo "error: the app at rest used $idle_pct % of a core over 10 s (at most 5 %)" >&2
  exit 1
fi

# File ▸ Export path…, then Save in the in-app dialog (File ▸ Export gait CSV… and Export
# simulation CSV… below are further down the same menu).
click "${DIACO_FILE_X:-18}" "${DIACO_FILE_Y:-12}"
click "${DIACO_EXPORT_PATH_X:-57}" "${DIACO_EXPORT_PATH_Y:-264}"
save_in_dialog
path_file=$(exported "$exports/*-path.json" "path JSON")
grep -q '"cells"' "$path_file" || { echo "error: $path_file holds no cells" >&2; exit 1; }
still_running "after the path export"

# The Robot tab by keyboard; the steering preset button sits under the robot picker.
DISPLAY="$display" xdotool windowfocus "$window" 2>/dev/null || true
DISPLAY="$display" xdotool key ctrl+3
sleep 1
click "${DIACO_STEERING_X:-127}" "${DIACO_STEERING_Y:-107}"
# The gait is checked in the background; then File ▸ Export gait CSV… through the dialog.
sleep 3
click "${DIACO_FILE_X:-18}" "${DIACO_FILE_Y:-12}"
click "${DIACO_EXPORT_GAIT_X:-65}" "${DIACO_EXPORT_GAIT_Y:-411}"
save_in_dialog
gait_file=$(exported "$exports/*-gait.csv" "gait CSV")
[ "$(wc -l <"$gait_file")" -gt 10 ] || { echo "error: $gait_file is too short" >&2; exit 1; }
still_running "after the gait export"

DISPLAY="$display" xdotool key ctrl+Return
sleep "${DIACO_SIMULATE_S:-10}"
click "${DIACO_FILE_X:-18}" "${DIACO_FILE_Y:-12}"
click "${DIACO_EXPORT_SIM_X:-85}" "${DIACO_EXPORT_SIM_Y:-457}"
save_in_dialog
sim_file=$(exported "$exports/*-sim.csv" "simulation CSV")
[ "$(wc -l <"$sim_file")" -gt 10 ] || { echo "error: $sim_file is too short" >&2; exit 1; }
DISPLAY="$display" xdotool key space
sleep 2
screenshot "$robot_shot"
robot_colours=$(convert "$robot_shot" -format %k info:)
still_running "in the Robot tab"
# The plots' lines and legends in the right-hand column differ from a blank panel's grey.
plots=$(convert "$robot_shot" -crop 340x600+930+50 -format %k info:)
if [ "$robot_colours" -lt 500 ] || [ "$plots" -lt 50 ]; then
  echo "error: the Robot tab screenshot $robot_shot looks empty ($robot_colours colours, $plots in the plots)" >&2
  exit 1
fi
# The 512² maze with the heat map of a paused run: press to painted cell, ten presses.
kill "$app_pid" 2>/dev/null || true
wait "$app_pid" 2>/dev/null || true
# A fresh start: no autosave of the first run to offer.
rm -rf "$work/data" "$work/config"
launch "$PWD/maps/large/maze-512-c32.json"
click "${DIACO_RUN_X:-27}" "${DIACO_RUN_Y:-130}"
sleep 5
click "${DIACO_PAUSE_X:-80}" "${DIACO_PAUSE_Y:-130}"
sleep 2
# Ten presses along the corridor above the maze's bottom row of walls (y = 683 at 1280×800).
latency=$(DISPLAY="$display" "$probe" latency 320 683 650 683 10)
still_running "on the 512² maze"
echo "gui smoke: $stroke; at rest $idle_pct % of a core; on the 512² maze $latency"
echo "gui smoke: window up, Run clicked ($colours colours in $shot); through the in-app dialog wrote $(basename "$path_file"), $(basename "$gait_file") ($(wc -l <"$gait_file") lines) and $(basename "$sim_file") ($(wc -l <"$sim_file") lines); Robot tab simulated, $robot_shot has $robot_colours colours ($plots in the plots)"
