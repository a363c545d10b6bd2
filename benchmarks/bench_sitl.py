"""Benchmark of the stepping simulator and the ArduPilot JSON backend (issue 31;
docs/performance.md, "Stepping simulator and SITL").

Run from the repository root::

    python benchmarks/bench_sitl.py --steps 20000 --frames 5000

1. ``fw.Stepper.step(1/400)`` from Python, sensors included (the returned sample), reference
   aircraft trimmed at 100 m/s, 1500 m: commands held, and new commands every step (5 values);
   with Dryden turbulence. Baselines in the same run: the compiled RK4 loop of ``fw.simulate``
   per step (no Python per step: the floor), and RK4 in Python over ``FreeWing.derivatives``
   (the way without the compiled step).
2. ``freewing sitl --ardupilot`` as its own process (the user's path), a client here playing
   SITL in lockstep over loopback (send a servo packet, wait for the JSON line): frames per
   second. Baseline: the same client against a bare UDP echo process (the loopback round trip
   without physics).
"""

from __future__ import annotations

import argparse
import os
import socket
import statistics
import struct
import subprocess
import sys
import time

import numpy as np
from machine import cpu_model

import freewing as fw
from freewing.simulation.simulate import integrate, prepare

DT = 1.0 / 400.0


def per_step(fn, n, reps=5, reset=None):
    """Median wall, best wall and median CPU time (us, the process's CPU time: what the
    call costs when the machine is shared) per call of fn() over reps rounds of n calls
    (``reset()`` before each round, not timed)."""
    walls, cpus = [], []
    for _ in range(reps):
        if reset is not None:
            reset()
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(n):
            fn()
        walls.append((time.perf_counter() - t0) / n * 1e6)
        cpus.append((time.process_time() - c0) / n * 1e6)
    return statistics.median(walls), min(walls), statistics.median(cpus)


def bench_stepper(n):
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0)
    st = fw.Stepper(model, tr)
    st.step(DT)
    rows = {"held": per_step(lambda: st.step(DT), n, reset=st.reset)}
    cmd = np.array([tr.elevator, tr.thrust, tr.hinge_moment, 0.0, 0.0])
    k = [0]

    def changing():
        k[0] += 1
        cmd[0] = tr.elevator + 1e-4 * (k[0] & 7)
        st.step(DT, cmd)

    rows["new commands"] = per_step(changing, n, reset=st.reset)
    gusty = fw.Stepper(model, tr, gust=fw.Dryden(sigma=2.0, airspeed=100.0), seed=1)
    rows["Dryden gusts"] = per_step(lambda: gusty.step(DT), n, reset=gusty.reset)
    run = prepare(model, tr.state, n * DT, dt=DT, inputs=tr.inputs, method="rk4")
    integrate(run, "rk4")
    rows["baseline: fw.simulate rk4 loop"] = tuple(v / n for v in per_step(
        lambda: integrate(run, "rk4"), 1))
    x = tr.state.copy()

    def python_rk4():
        k1 = model.derivatives(x, tr.inputs)
        k2 = model.derivatives(x + 0.5 * DT * k1, tr.inputs)
        k3 = model.derivatives(x + 0.5 * DT * k2, tr.inputs)
        k4 = model.derivatives(x + DT * k3, tr.inputs)
        x[:] = x + DT / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)

    rows["baseline: RK4 in Python"] = per_step(python_rk4, max(n // 20, 200),
                                               reset=lambda: x.__setitem__(slice(None),
                                                                           tr.state))
    return rows


ECHO = """
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", int(sys.argv[-1])))
line = b"\\n" + b"x" * 400 + b"\\n"
while True:
    data, addr = s.recvfrom(4096)
    s.sendto(line, addr)
"""


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def cpu_seconds(pid) -> float:
    """User + system CPU time (s) of process pid so far (Linux /proc/<pid>/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def lockstep(port, frames, warm=200, pid=None, cpu=None):
    """Frames per second of a lockstep client (the first ``warm`` frames not timed); with pid,
    cpu (a dict) gets the server's CPU time per timed frame (us)."""
    pkt = [struct.pack("<HHI16H", 18458, 400, k, *([1500] * 5 + [0] * 11))
           for k in range(frames + warm)]
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as c:
        c.settimeout(10.0)
        deadline = time.time() + 120.0
        while True:  # wait for the server to listen
            try:
                c.sendto(pkt[0], ("127.0.0.1", port))
                c.recv(65536)
                break
            except (TimeoutError, ConnectionRefusedError):
                if time.time() > deadline:
                    raise
        for k in range(1, warm):
            c.sendto(pkt[k], ("127.0.0.1", port))
            c.recv(65536)
        t0 = time.perf_counter()
        c0 = cpu_seconds(pid) if pid else 0.0
        for k in range(warm, warm + frames):
            c.sendto(pkt[k], ("127.0.0.1", port))
            c.recv(65536)
        rate = frames / (time.perf_counter() - t0)
        if pid:
            cpu["us"] = (cpu_seconds(pid) - c0) / frames * 1e6
        return rate


def served(args, frames):
    """(frames/s, server CPU us per frame) of a lockstep client against the server process
    ``args`` (given the port as its last argument)."""
    port = free_port()
    server = subprocess.Popen([*args, str(port)], stdout=subprocess.DEVNULL)
    cpu = {}
    try:
        return lockstep(port, frames, pid=server.pid, cpu=cpu), cpu["us"]
    finally:
        server.terminate()
        server.wait(timeout=10)


def bench_backend(frames):
    """{name: (frames/s, server CPU us per frame)}: the backend and the echo baseline."""
    return {"freewing sitl --ardupilot": served([sys.executable, "-m", "freewing", "sitl",
                                                 "--ardupilot", "--idle", "20", "--port"],
                                                frames),
            "baseline: UDP echo process": served([sys.executable, "-c", ECHO], frames)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--frames", type=int, default=5000)
    args = ap.parse_args()
    print(f"# {cpu_model()}, {os.cpu_count()} cores, {time.strftime('%Y-%m-%d %H:%M')}")
    print("\n| Stepper.step(1/400 s), sensors included | median us | best us | CPU us |\n"
          "|---|---|---|---|")
    for name, (med, best, cpu) in bench_stepper(args.steps).items():
        print(f"| {name} | {med:.1f} | {best:.1f} | {cpu:.1f} |")
    print("\n| lockstep over loopback | frames/s | server CPU us per frame |\n|---|---|---|")
    for name, (rate, us) in bench_backend(args.frames).items():
        print(f"| {name} | {rate:.0f} | {us:.0f} |")


if __name__ == "__main__":
    main()
