"""``freewing sitl --ardupilot``: the free wing as ArduPilot SITL's JSON physics backend
(docs/sitl.md)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import ConfigError
from .app import app
from .common import CONFIG_OPTION, console, load_aircraft


@app.command()
def sitl(
    ardupilot: bool = typer.Option(False, "--ardupilot", help="Serve ArduPilot SITL's JSON "
                                   "backend (sim_vehicle.py --model JSON:127.0.0.1)."),
    config: Path | None = CONFIG_OPTION,
    channels: Path | None = typer.Option(None, "--channels", help="Channel file (TOML): servo "
                                         "channel, PWM range, control range and reversal per "
                                         "control (default: centred on the trim, ArduPlane's "
                                         "channels 1-4, hinge motor on 5)."),
    write_channels: Path | None = typer.Option(None, "--write-channels", help="Write the "
                                               "default channel file here and exit."),
    host: str = typer.Option("127.0.0.1", "--host", help="Address to listen on."),
    port: int = typer.Option(9002, "--port", help="UDP port to listen on."),
    airspeed: float = typer.Option(100.0, "--airspeed", help="Trim airspeed at the start "
                                   "[m/s]."),
    altitude: float = typer.Option(1500.0, "--altitude", help="Altitude of the start [m]."),
    max_step: float = typer.Option(1.0 / 400.0, "--max-step", help="Longest RK4 substep [s]."),
    max_dt: float = typer.Option(0.05, "--max-dt", help="Longest physics step per frame [s], "
                                 "whatever frame_rate asks."),
    sigma: float = typer.Option(0.0, "--sigma", help="Dryden u, v and w intensity [m/s] "
                                "(0 = calm air)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the turbulence (differs from the "
                             "API's None, a fresh draw: an autopilot test meets the same air "
                             "every time)."),
    frames: int | None = typer.Option(None, "--frames", help="Stop after this many frames."),
    idle: float | None = typer.Option(None, "--idle", help="Stop after this many seconds "
                                      "without a packet [s] (default: serve until Ctrl-C)."),
) -> None:
    """Fly the free wing as an autopilot's physics in the loop: one model step per servo packet,
    answered with IMU, position, velocity, attitude and air data [SI, rad]."""
    if not ardupilot:
        raise ConfigError("sitl: choose the autopilot's protocol: --ardupilot (ArduPilot SITL's "
                          "JSON backend)")  # fmt: skip
    import freewing as fw

    from ..bridges.ardupilot import ArduPilotBackend
    from ..bridges.channels import (
        ChannelMap,
        channel_file_text,
        default_channel_file,
        read_channel_file,
    )
    from ..io import atomic_write_text
    from ..simulation import CONTROL_NAMES

    ac = load_aircraft(config)
    con = console()
    if write_channels is not None:
        text = channel_file_text(default_channel_file(ac))
        atomic_write_text(write_channels, text)
        con.print(f"wrote {write_channels}")
        return
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=airspeed, altitude=altitude)
    spec = default_channel_file(ac) if channels is None else read_channel_file(channels)
    trim_cmd = [getattr(tr.inputs, n) for n in CONTROL_NAMES]
    cmap = ChannelMap(spec, trim_cmd, str(channels or "default channel map"))
    gust = fw.Dryden(sigma=sigma, airspeed=airspeed) if sigma > 0.0 else None
    stepper = fw.Stepper(model, tr, max_step=max_step, gust=gust, seed=seed)
    air = f"Dryden sigma {sigma:g} m/s" if gust else "calm air"
    with ArduPilotBackend(stepper, cmap, host, port, max_dt=max_dt,
                          log=lambda line: con.print(line, markup=False)) as backend:
        con.print(f"freewing sitl: ArduPilot JSON backend on udp {backend.host}:{backend.port}; "
                  f"trimmed level flight at {airspeed:g} m/s, {altitude:g} m "
                  f"({air}); channels "
                  + ", ".join(f"{n} {c}" for n, c in cmap.channels.items()), markup=False)
        con.print("start ArduPlane: sim_vehicle.py -v ArduPlane --model JSON:127.0.0.1 "
                  "(docs/sitl.md); Ctrl-C stops", markup=False)
        try:
            stats = backend.serve(max_frames=frames, idle_timeout=idle)
        except KeyboardInterrupt:
            con.print("stopped", markup=False)
            return
    con.print(f"served {stats.frames} frames ({stats.steps} steps, {stats.duplicates} repeated, "
              f"{stats.resets} resets, {stats.lost} lost, "
              f"{sum(stats.bad.values())} bad packets) in {stats.wall:.2f} s"
              + (f"; {stats.ended}" if stats.ended else ""), markup=False)
