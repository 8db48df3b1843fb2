"""The lines every LIGGGHTS scene of the tests and benchmarks starts with, written once.

    script = scene.header(dimension=2, boundary="f f p") + scene.box(lo, hi) + ...
"""
from __future__ import annotations


def header(atom_style: str = "sphere", dimension: int | None = None,
           boundary: str | None = None, processors: str | None = None) -> str:
    """SI units, the atom style, an atom map (the bonds find their partners by id), newton off
    and ghost velocities (the granular pair styles need both); dimension, boundary and the
    processor grid only where given (a read_restart brings its own dimension and boundary)."""
    lines = ["units si", f"atom_style {atom_style}", "atom_modify map array"]
    if dimension is not None:
        lines.append(f"dimension {dimension}")
    if boundary is not None:
        lines.append(f"boundary {boundary}")
    lines += ["newton off", "communicate single vel yes"]
    if processors is not None:
        lines.append(f"processors {processors}")
    return "\n".join(lines) + "\n"


def box(lo, hi, types: int = 1) -> str:
    """The simulation box from the corner lo to hi (3 numbers each, m) with `types` atom types."""
    bounds = " ".join(f"{float(a)!r} {float(b)!r}" for a, b in zip(lo, hi))
    return f"region box block {bounds} units box\ncreate_box {types} box\n"


def contact_properties(kn: float, kt: float, gamman: float, gammat: float, mu: float) -> str:
    """The one-type property/global lines of a hooke/stiffness contact with tangential history:
    normal and tangential stiffness (N/m), damping (1/s per unit m*), friction coefficient."""
    values = {"kn": kn, "kt": kt, "gamman": gamman, "gammat": gammat, "coefficientFriction": mu}
    return "".join(f"fix m_{name} all property/global {name} peratomtypepair 1 {value!r}\n"
                   for name, value in values.items())
