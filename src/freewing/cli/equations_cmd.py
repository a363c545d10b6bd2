"""``freewing equations``: derive, verify the committed generated code, export LaTeX."""

from __future__ import annotations

import time
from pathlib import Path

import typer
from rich.console import Console

from ..io import atomic_write_text
from .app import app
from .common import writable_file

#: The equations' form, printed by every run (docs/equations.md; Lagrange's equations in
#: quasi-coordinates, paper Eqs. 15, 16); ``--latex`` writes every term.
EQUATIONS = """\
  kinematics  q̇ = Bᵀ(q) ω          q = (x, y, z, φ, θ, ψ, θ_w), ω = (u, v, w, p, q, r, s)
  dynamics    M(q) ω̇ = F(q, ω, u) − c(q, ω)   (mass matrix M, Coriolis and centripetal c,
              gravity, thrust, hinge moment, damping and aerodynamics in F)
  --latex FILE writes every term of M, c and F as LaTeX."""


@app.command()
def equations(
    latex: Path | None = typer.Option(None, "--latex", help="Write the equations as LaTeX. "
                                      "Its folder is created if missing; checked writable "
                                      "before any work.", callback=writable_file),
    regenerate: bool = typer.Option(
        False, "--regenerate", help="Rewrite the generated module from the derivation."
    ),
) -> None:
    """Derive the equations of motion symbolically, check the generated code, export LaTeX."""
    run(latex=latex, regenerate=regenerate)


def run(latex: Path | None, regenerate: bool) -> None:
    from ..equations import codegen
    from ..equations.derivation import derive

    console = Console()
    t0 = time.perf_counter()
    with console.status("deriving the equations of motion (SymPy)"):
        d = derive()
        source = codegen.generate_source(d)
    t_derive = time.perf_counter() - t0
    committed = codegen.GENERATED_PATH.read_text()
    if regenerate:
        atomic_write_text(codegen.GENERATED_PATH, source)
        console.print(f"wrote {codegen.GENERATED_PATH}")
    elif source == committed:
        console.print(f"generated code is up to date ({codegen.GENERATED_PATH.name})")
    else:
        console.print(
            "[yellow]generated code differs from a fresh derivation "
            "(different SymPy version or edited derivation); run with --regenerate[/yellow]"
        )
    console.print(
        f"7 degrees of freedom, 14 first-order equations; derivation + generation "
        f"{t_derive:.2f} s"
    )
    console.print(EQUATIONS, markup=False)
    if latex is not None:
        from ..equations.latex import latex_document

        atomic_write_text(latex, latex_document(d))
        console.print(f"wrote {latex}")
