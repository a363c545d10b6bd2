"""The one validation table (:data:`freewing.quantities.QUANTITIES`) attached to every command:
each option named like a quantity of the table (``--sigma``, ``--length-scale``, ``--dt``,
``--workers``, ...), each comma-separated list of one (``--sigmas``, ``--speeds``), the Dask
``--scheduler`` address and the values of ``--disperse`` are checked while the command line is
parsed, before any work, with the same range and message in every command."""

from __future__ import annotations

from ..quantities import LISTS, QUANTITIES, check, check_list, scheduler_address


def _disperse(values, flag: str) -> None:
    from ..errors import ConfigError

    for text in values:
        name, sep, value = str(text).partition("=")
        if sep:
            try:
                sigma = float(value)
            except ValueError:
                raise ConfigError(f"{flag} {text!r}: {value!r} is not a number") from None
            check("dispersion", sigma, f"{flag} {name.strip()}")


def _checker(name: str):
    """The check of option ``name`` (called with the value and the flag), or None."""
    if name in QUANTITIES:
        return lambda v, flag: check(name, v, flag)
    if name in LISTS:
        return lambda v, flag: check_list(name, v, flag)
    if name == "scheduler":
        return lambda v, flag: scheduler_address(v, flag)
    if name == "disperse":
        return _disperse
    return None


def _wrap(param, test) -> None:
    old = param.callback
    flag = max(param.opts, key=len) if param.opts else param.name

    def callback(ctx, p, value):
        if value is not None and not ctx.resilient_parsing:
            test(value, flag)
        return old(ctx, p, value) if old is not None else value

    param.callback = callback
    param.freewing_checked = True


def install(command) -> None:
    """Attach the table's checks to every option of ``command`` and its subcommands (once)."""
    for param in getattr(command, "params", []):
        if param.param_type_name != "option" or getattr(param, "freewing_checked", False):
            continue
        test = _checker(param.name)
        if test is not None:
            _wrap(param, test)
    for sub in getattr(command, "commands", {}).values():
        install(sub)
