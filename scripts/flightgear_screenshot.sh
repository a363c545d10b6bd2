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

# small window, the cheapest rendering (software OpenGL under Xvfb on a shared machine takes
# seconds per frame), the cockpit view (the horizon shows the fuselage's attitude), no sound,
# no AI traffic
DISPLAY=$DISPLAY_NUM setsid dbus-run-session -- "$FGFS" --fdm=null \
    --native-fdm=socket,in,60,,5502,udp \
    --airport=PHNL --aircraft=c172p --timeofday=noon --geometry=800x500 \
    --disable-sound --disable-ai-traffic --disable-splash-screen --disable-real-weather-fetch \
    --disable-clouds --disable-clouds3d --disable-random-objects --disable-random-vegetation \
    --disable-random-buildings --disable-horizon-effect --disable-enhanced-lighting \
    --disable-specular-highlight --fog-fastest --visibility=20000 \
    --prop:/sim/rendering/shaders/quality-level=0 \
    --prop:/sim/menubar/visibility=false --launcher=false > "$WORK/fgfs.log" 2>&1 &
FG=$!
echo "FlightGear log: $WORK/fgfs.log"

# FlightGear starts slowly (minutes): feed the first frame of the mission until its window has
# shown the scene for 30 s. Then replay the mission at real time into it; at the middle of the
# pull-up, the zero-g arc and the pull-out hold that frame until FlightGear has read its UDP
# queue empty twice (it reads once per drawn frame; /proc/net/udp), and grab the display.
python - "$WORK" "$LAT" "$LON" "$OUT" "$DISPLAY_NUM" <<'PYEOF'
import math, os, socket, sys, time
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


def queued() -> int:
    """Bytes waiting in FlightGear's UDP socket on port 5502."""
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            cols = line.split()
            if cols[1].endswith(":157E"):
                return int(cols[4].split(":")[1], 16)
    return 0


def hold(i, seconds=None, reads=0):
    """Send frame i at 30 Hz for ``seconds``, or until FlightGear drained its queue ``reads``
    times (at most 600 s)."""
    t0, seen, full = time.time(), 0, False
    while True:
        sock.sendto(packer.pack_result_row(res, i), target)
        time.sleep(1 / 30)
        q = queued()
        if q > 4096:
            full = True
        elif full and q < 1024:
            seen, full = seen + 1, False
        if seconds is not None and time.time() - t0 >= seconds:
            return
        if seconds is None and (seen >= reads or time.time() - t0 > 600):
            return


t0 = time.time()
limit = float(os.environ.get("FG_WARMUP", "1500"))
drawn = 0
while time.time() - t0 < limit and drawn < 30:  # the scene drawn for 30 s in a row
    hold(0, 1.0)
    colours = ImageGrab.grab(xdisplay=display).convert("RGB").getcolors(1 << 16)
    drawn = drawn + 1 if colours is None or len(colours) > 200 else 0  # not the splash
print(f"scene up after {time.time() - t0:.0f} s", flush=True)
spans = {}
for part in res.end_message.split(": ", 1)[1].split("; "):
    name, span = part.split(" ")[0], part.split(" ")[1]
    a, b = (float(v) for v in span.split("-"))
    spans[name] = 0.5 * (a + b)
wanted = {k: spans[k] for k in ("pull-up", "arc", "pull-out")}
print("shots at", wanted, flush=True)
taken = set()
for t, i, f in paced(res.time, 1.0, 30.0):
    sock.sendto(packer.pack_result_row(res, i, f), target)
    for name, ts in wanted.items():
        if name not in taken and t >= ts:
            t_hold = time.time()
            hold(i, reads=3)
            path = Path(out) / f"flightgear-zero-g-{name}.png"
            ImageGrab.grab(xdisplay=display).save(path)
            taken.add(name)
            print("saved", path, f"t = {res.time[i]:.2f} s: altitude {-res.states[i, 2]:.0f} m, "
                  f"pitch {math.degrees(res.states[i, 4]):.1f} deg, theta_w "
                  f"{math.degrees(res.states[i, 6]):.2f} deg (held {time.time() - t_hold:.0f} s)",
                  flush=True)
PYEOF
