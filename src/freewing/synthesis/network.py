"""A linear network assembled block by block: each block's input is a linear combination of
signals already built (the network's external inputs and earlier blocks' outputs), so the
assembly is a cascade with no algebraic loop and the result is exact (state-space series and
parallel connection: e.g. Zhou, Doyle & Glover, *Robust and Optimal Control*, sec. 3.6).

A :class:`Signal` is a row pair (c, d): signal = c x + d w, x the network's states so far
and w its external inputs. Used by :mod:`freewing.synthesis.plant`.
"""

from __future__ import annotations

import control
import numpy as np


class Signal:
    """A linear combination c x + d w of the states x and external inputs w of a network."""

    def __init__(self, net: Network, c: np.ndarray, d: np.ndarray):
        self.net, self.c, self.d = net, c, d

    def _cx(self) -> np.ndarray:
        return np.pad(self.c, (0, self.net.nstates - self.c.size))

    def __add__(self, other: Signal) -> Signal:
        return Signal(self.net, self._cx() + other._cx(), self.d + other.d)

    def __sub__(self, other: Signal) -> Signal:
        return self + other * -1.0

    def __mul__(self, k: float) -> Signal:
        return Signal(self.net, self._cx() * float(k), self.d * float(k))

    __rmul__ = __mul__


class Network:
    """External inputs named ``inputs``; add blocks with :meth:`block`; finish with
    :meth:`system`."""

    def __init__(self, inputs):
        self.inputs = list(inputs)
        self.states: list[str] = []
        self.A = np.zeros((0, 0))
        self.B = np.zeros((0, len(self.inputs)))

    @property
    def nstates(self) -> int:
        return len(self.states)

    def input(self, name: str) -> Signal:
        d = np.zeros(len(self.inputs))
        d[self.inputs.index(name)] = 1.0
        return Signal(self, np.zeros(self.nstates), d)

    def zero(self) -> Signal:
        return Signal(self, np.zeros(self.nstates), np.zeros(len(self.inputs)))

    def block(self, sys, inputs: list[Signal], prefix: str) -> list[Signal]:
        """Add the state-space ``sys`` (A, B, C, D) driven by ``inputs`` (one signal per input
        of ``sys``); its states are named ``prefix`` + its state names; returns its outputs."""
        A, B, C, D = (np.atleast_2d(np.asarray(m, float)) for m in (sys.A, sys.B, sys.C, sys.D))
        n0, nb = self.nstates, A.shape[0]
        Ux = np.array([s._cx() for s in inputs]).reshape(len(inputs), n0)
        Uw = np.array([s.d for s in inputs]).reshape(len(inputs), len(self.inputs))
        if nb:
            self.A = np.block([[self.A, np.zeros((n0, nb))], [B @ Ux, A]])
            self.B = np.vstack([self.B, B @ Uw])
            names = getattr(sys, "state_labels", None) or [f"x{i}" for i in range(nb)]
            self.states += [f"{prefix}{s}" for s in names]
        return [Signal(self, np.concatenate([D[i] @ Ux, C[i]]) if nb else D[i] @ Ux,
                       D[i] @ Uw) for i in range(D.shape[0])]  # fmt: skip

    def system(self, outputs: dict[str, Signal], name: str) -> control.StateSpace:
        """The network as a StateSpace with the named ``outputs``."""
        C = np.array([s._cx() for s in outputs.values()]).reshape(len(outputs), self.nstates)
        D = np.array([s.d for s in outputs.values()]).reshape(len(outputs), len(self.inputs))
        return control.ss(self.A, self.B, C, D, states=self.states, inputs=self.inputs,
                          outputs=list(outputs), name=name)  # fmt: skip
