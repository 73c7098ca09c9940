#!/usr/bin/env bash
# Smoke test of the moit window on a virtual X display with software Vulkan (lavapipe):
# start the app, take a screenshot after a few seconds, check that the app was still
# alive and that the image is not blank.
#
#   .ci/app-screenshot.sh [BINARY] [SHOT.png] [SCENARIO]
#
# BINARY defaults to target/release/moit-app (this script builds nothing), SHOT.png to
# target/app-shot.png. Needs the apt packages
#   mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri xvfb xauth
#   libxkbcommon-x11-0 libx11-xcb1 libxcursor1 libxi6 libxrandr2 imagemagick
# With xdotool installed it also clicks "Export PNG" and checks the exported phase
# portrait (EXPORT_CHECK=0 skips that).
# Environment: WAIT (seconds before the shot, default 9), DISPLAY_NUM (default 99),
# MIN_STDDEV (blank threshold, default 0.02). The app's stderr (with its frame-time log,
# MOIT_APP_FRAME_LOG=1: every 2 s the mean, p50 and p95 frame time, fps, ui() time and
# the process's CPU time per frame) goes to SHOT.log; the last summary is printed. It
# fails only for a crash or a blank screenshot, never for a slow frame rate.
set -u

BIN=${1:-target/release/moit-app}
SHOT=${2:-target/app-shot.png}
SCENARIO=${3:-}
WAIT=${WAIT:-9}
DISPLAY_NUM=${DISPLAY_NUM:-99}
MIN_STDDEV=${MIN_STDDEV:-0.02}
LOG="${SHOT%.png}.log"

fail() {
    echo "app-screenshot: FAIL: $*" >&2
    exit 1
}

[ -x "$BIN" ] || fail "no executable at $BIN (build it first: cargo build --release --workspace)"
for tool in Xvfb import convert; do
    command -v "$tool" >/dev/null || fail "$tool not found (install xvfb and imagemagick)"
done
mkdir -p "$(dirname "$SHOT")"
rm -f "$SHOT"

XVFB_PID=""
APP_PID=""
SETTINGS_DIR=""
cleanup() {
    if [ -n "$APP_PID" ]; then kill "$APP_PID" 2>/dev/null; wait "$APP_PID" 2>/dev/null; fi
    if [ -n "$XVFB_PID" ]; then kill "$XVFB_PID" 2>/dev/null; wait "$XVFB_PID" 2>/dev/null; fi
    if [ -n "$SETTINGS_DIR" ]; then rm -rf "$SETTINGS_DIR"; fi
}
trap cleanup EXIT

Xvfb ":$DISPLAY_NUM" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
XVFB_PID=$!
for _ in $(seq 50); do
    [ -e "/tmp/.X11-unix/X$DISPLAY_NUM" ] && break
    sleep 0.1
done
kill -0 "$XVFB_PID" 2>/dev/null || fail "Xvfb :$DISPLAY_NUM did not start (display in use?)"

# A fresh settings directory, so a previous run's last scenario does not leak in.
SETTINGS_DIR=$(mktemp -d)
export XDG_DATA_HOME=$SETTINGS_DIR XDG_CONFIG_HOME=$SETTINGS_DIR
# The app runs in the settings directory, so the export check below writes there; a
# scenario given as a relative file path is made absolute first.
BIN_ABS=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
LOG_ABS=$(cd "$(dirname "$LOG")" && pwd)/$(basename "$LOG")
if [ -n "$SCENARIO" ] && [ -f "$SCENARIO" ]; then
    SCENARIO=$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")
fi
# shellcheck disable=SC2086
(cd "$SETTINGS_DIR" && DISPLAY=":$DISPLAY_NUM" MOIT_APP_FRAME_LOG=1 WAYLAND_DISPLAY='' \
    exec "$BIN_ABS" $SCENARIO 2>"$LOG_ABS") &
APP_PID=$!

sleep "$WAIT"
if ! kill -0 "$APP_PID" 2>/dev/null; then
    wait "$APP_PID"
    code=$?
    APP_PID=""
    echo "--- app stderr ($LOG) ---" >&2
    tail -n 40 "$LOG" >&2
    fail "moit-app exited (code $code) before the screenshot was taken"
fi

DISPLAY=":$DISPLAY_NUM" import -window root "$SHOT" || fail "import could not take a screenshot"
kill -0 "$APP_PID" 2>/dev/null || fail "moit-app died while the screenshot was taken"

stddev=$(convert "$SHOT" -format '%[fx:standard_deviation]' info:) || fail "convert could not read $SHOT"
colors=$(convert "$SHOT" -format '%k' info:)
echo "app-screenshot: $SHOT: standard deviation $stddev, $colors colours"
# The frame-time summary (informational: a slow machine never fails this check). The
# first window holds start-up, so the last one is shown, with the renderer line.
grep -m 1 'moit-app: renderer' "$LOG" | sed 's/^/app-screenshot: /' || true
frame_line=$(grep 'moit-app: .* frames: frame time' "$LOG" | tail -n 1 || true)
if [ -n "$frame_line" ]; then
    echo "app-screenshot: ${frame_line#moit-app: }"
else
    echo "app-screenshot: no frame-time summary in $LOG (fewer than 2 s of frames?)"
fi
awk -v s="$stddev" -v m="$MIN_STDDEV" 'BEGIN { exit !(s > m) }' \
    || fail "the screenshot looks blank (standard deviation $stddev <= $MIN_STDDEV)"
[ "$colors" -gt 16 ] || fail "the screenshot has only $colors colours: nothing was drawn"
# "Export PNG" on the real renderer: click the top bar's button (its place in the default
# 1280x760 window at the screen's corner, as Xvfb without a window manager puts it; the
# top bar is the same for every scenario) and check the phase portrait's PNG appears and
# is not blank. Needs xdotool; skipped without it.
if command -v xdotool >/dev/null && [ "${EXPORT_CHECK:-1}" = 1 ]; then
    DISPLAY=":$DISPLAY_NUM" xdotool mousemove 886 12 click 1 || fail "xdotool could not click"
    png="$SETTINGS_DIR/moit-export-phase.png"
    for _ in $(seq 50); do
        [ -s "$png" ] && break
        sleep 0.1
    done
    if [ ! -s "$png" ]; then
        tail -n 20 "$LOG" >&2
        fail "Export PNG wrote no $png"
    fi
    sleep 0.5
    pstd=$(convert "$png" -format '%[fx:standard_deviation]' info:) || fail "convert could not read $png"
    size=$(convert "$png" -format '%wx%h' info:)
    echo "app-screenshot: Export PNG wrote the phase portrait, $size, standard deviation $pstd"
    awk -v s="$pstd" -v m="$MIN_STDDEV" 'BEGIN { exit !(s > m) }' \
        || fail "the exported phase portrait looks blank (standard deviation $pstd)"
    kill -0 "$APP_PID" 2>/dev/null || fail "moit-app died while exporting"
fi
echo "app-screenshot: OK"
