"""``freewing fgfs [RESULTS_FILE]``: stream a run to FlightGear as FGNetFDM packets (version
24, UDP), so that FlightGear shows the fuselage's attitude and the wing's incidence
(docs/sitl.md)."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .common import CONFIG_OPTION, console, load_aircraft


@app.command()
def fgfs(
    results_file: Path | None = typer.Argument(None, help="A time series written by freewing "
                                               "simulate --out or mission --out (Parquet or "
                                               "CSV); none: fly the zero-g mission now."),
    host: str = typer.Option("127.0.0.1", "--host", help="FlightGear's host."),
    port: int = typer.Option(5502, "--port", help="FlightGear's --native-fdm UDP port."),
    speed: float = typer.Option(1.0, "--speed", help="Replay speed: 1 = real time, 2 = twice "
                                "as fast."),
    rate: float = typer.Option(60.0, "--rate", help="Packets per wall-clock second [Hz]."),
    lat: float = typer.Option(37.6189, "--lat", help="Latitude of the run's origin [deg]."),
    lon: float = typer.Option(-122.375, "--lon", help="Longitude of the run's origin [deg]."),
    ground: float = typer.Option(0.0, "--ground", help="Ground elevation at the origin, for "
                                 "agl [m]."),
    repeat: int = typer.Option(1, "--repeat", help="Stream the run this many times."),
    config: Path | None = CONFIG_OPTION,
) -> None:
    """Stream a run to FlightGear (start it with fgfs --fdm=null
    --native-fdm=socket,in,60,,5502,udp): position, attitude, rates, air data, the payload's
    specific force, the surfaces, and the hinge angle theta_w in the flap fields."""
    import socket

    from ..bridges.flightgear import FdmPacker
    from ..bridges.replay import paced, read_result
    from ..validation import number

    number("--speed", speed, 0.0, 1e4, low_open=True)
    number("--rate", rate, 0.0, 1000.0, low_open=True, unit="Hz")
    number("--repeat", repeat, 1, 10**6)
    con = console()
    if results_file is None:
        from ..scenarios.mission import MissionSpec
        from ..scenarios.mission_flight import fly
        from ..scenarios.mission_series import mission_result

        spec = MissionSpec(aircraft=load_aircraft(config))
        con.print(f"flying the zero-g mission ({spec.control}, {spec.airspeed:g} m/s, "
                  f"{spec.altitude:g} m) ...", markup=False)
        res = mission_result(fly(spec, metrics=False))
        what = "the zero-g mission"
    else:
        res = read_result(results_file)
        what = str(results_file)
    packer = FdmPacker(load_aircraft(config).limits, (lat, lon), ground)
    con.print(f"streaming {what} ({res.end_time:.1f} s) to udp {host}:{port} at {speed:g}x "
              f"real time, {rate:g} packets/s", markup=False)
    sent = 0
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        for _ in range(repeat):
            for _, i, f in paced(res.time, speed, rate):
                sock.sendto(packer.pack_result_row(res, i, f), (host, port))
                sent += 1
    con.print(f"sent {sent} packets", markup=False)
