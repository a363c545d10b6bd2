"""Bridges to the tools a UAV team flies with: ArduPilot SITL's JSON physics backend
(:mod:`.ardupilot`, with the channel file of :mod:`.channels`), FlightGear's native FDM output
(:mod:`.flightgear`) and the replay of any result file at real time or a multiple
(:mod:`.replay`). Each runs the model through :class:`freewing.Stepper` or streams a finished
run; docs/sitl.md."""
