#!/usr/bin/env bash
# A real FlightGear fed by `freewing fgfs` replaying the zero-g mission (issue 31; not run in CI).
# Needs the Debian packages: apt-get install -y flightgear xvfb
#
# 1. fly the zero-g mission and write its time series (mission.parquet)
# 2. start FlightGear under Xvfb with its own FDM off, reading FGNetFDM packets on udp 5502
# 3. replay the mission into it at real time, and take screenshots of the X display at chosen
#    mission times (PIL's ImageGrab on the Xvfb display)
#
# Usage: scripts/flightgear_screenshot.sh [OUT_DIR]   (default docs/img)
# The Debian scenery covers Hawaii (and Iceland), so the run's origin is Honolulu (PHNL).
set -euo pipefail
OUT=${1:-docs/img}
WORK=$(mktemp -d)
DISPLAY_NUM=${DISPLAY_NUM:-:99}
FGFS=${FGFS:-/usr/games/fgfs}
LAT=21.3187 LON=-157.9225 # PHNL
mkdir -p "$OUT"

python -m freewing mission --out "$WORK" --json > "$WORK/mission.json"

Xvfb "$DISPLAY_NUM" -screen 0 1280x800x24 -nolisten tcp &
XVFB=$!
cleanup() { kill -- -"$FG" 2>/dev/null || true; kill "$XVFB" 2>/dev/null || true; }
trap cleanup EXIT
sleep 2

# chase view (view 1) from behind, noon, no sound, no AI traffic, no splash
# (a session bus of its own: without one FlightGear 2020.3 aborts in D-Bus)
DISPLAY=$DISPLAY_NUM setsid dbus-run-session -- "$FGFS" --fdm=null --native-fdm=socket,in,60,,5502,udp \
    --airport=PHNL --aircraft=c172p --timeofday=noon --geometry=1280x800 \
    --disable-sound --disable-ai-traffic --disable-splash-screen --disable-real-weather-fetch \
    --prop:/sim/current-view/view-number=1 --prop:/sim/menubar/visibility=false \
    --launcher=false > "$WORK/fgfs.log" 2>&1 &
FG=$!
echo "FlightGear log: $WORK/fgfs.log"

# FlightGear starts slowly under software rendering (minutes): feed the first frame of the
# mission until its window has shown the scene for 30 s, then replay the whole mission
python - "$WORK" "$LAT" "$LON" "$OUT" "$DISPLAY_NUM" <<'EOF'
import socket, sys, threading, time
from pathlib import Path

from PIL import ImageGrab

import freewing as fw
from freewing.bridges.flightgear import FdmPacker
from freewing.bridges.replay import paced, read_result

work, lat, lon, out, display = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5]
res = read_result(Path(work) / "mission.parquet")
packer = FdmPacker(fw.Aircraft.reference().limits, (lat, lon))
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
target = ("127.0.0.1", 5502)
t0 = time.time()
limit = float(__import__("os").environ.get("FG_WARMUP", "1200"))
drawn = 0
while time.time() - t0 < limit and drawn < 30:  # the scene drawn for 30 s in a row
    for _ in range(30):
        sock.sendto(packer.pack_result_row(res, 0), target)
        time.sleep(1 / 30)
    colours = ImageGrab.grab(xdisplay=display).convert("RGB").getcolors(1 << 16)
    drawn = drawn + 1 if colours is None or len(colours) > 200 else 0  # not the splash
print(f"scene up after {time.time() - t0:.0f} s", flush=True)
# screenshots at the pull-up, in the zero-g arc and at the pull-out (mission times, s)
phases = {p.split(" ")[0]: p for p in res.end_message.split(": ", 1)[1].split("; ")}
shots = {}
for line in phases.values():
    name, span = line.split(" ")[0], line.split(" ")[1]
    start, end = (float(v) for v in span.split("-"))
    shots[name] = 0.5 * (start + end)
wanted = {k: v for k, v in shots.items() if k in ("pull-up", "arc", "pull-out")}
print("shots at", wanted, flush=True)
taken = set()
for t, i, f in paced(res.time, 1.0, 30.0):
    sock.sendto(packer.pack_result_row(res, i, f), target)
    for name, ts in wanted.items():
        if name not in taken and t >= ts:
            time.sleep(0.5)  # let FlightGear draw the frame
            img = ImageGrab.grab(xdisplay=display)
            path = Path(out) / f"flightgear-zero-g-{name}.png"
            img.save(path)
            taken.add(name)
            print("saved", path, f"t = {t:.1f} s", flush=True)
EOF
