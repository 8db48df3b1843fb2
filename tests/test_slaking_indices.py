"""The engineers' slaking indices (postprocess/slaking_indices.py) on synthetic fragment
dumps with known answers: the mesh equivalent, Id per cycle, the jar slake classes 1-6, the
rattlers left out, and the fractures count (Cauchy-Crofton)."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "postprocess"))
import slaking_indices as si  # noqa: E402

R = 0.5e-3


def test_jar_classes_follow_the_stated_mapping():
    mesh = 2e-3
    whole = {1: (100.0, 0.03)}
    assert si.jar_class(whole, mesh, 0.0) == 6
    assert si.jar_class(whole, mesh, 1.5) == 5
    assert si.jar_class(whole, mesh, 3.0) == 4
    spalled = {1: (92.0, 0.03), 2: (8.0, 0.001)}          # still one piece: 92 %
    assert si.jar_class(spalled, mesh, 0.05) == 6
    halves = {1: (50.0, 0.02), 2: (50.0, 0.02)}
    assert si.jar_class(halves, mesh, 9.0) == 3
    chips = {k: (10.0, 0.005) for k in range(10)}          # ten chips above the mesh
    assert si.jar_class(chips, mesh, 9.0) == 2
    mud = {**{k: (1.0, 0.001) for k in range(60)}, 99: (40.0, 0.01)}
    assert si.jar_class(mud, mesh, 9.0) == 1


def test_fractures_count_bonds_one_straight_crack_cuts():
    # 10,000 bonds of 1 mm in a 100 mm specimen: one crack across cuts 2e4/(100 pi) bonds
    per_crack = 10000 * 2 * 1e-3 / (math.pi * 0.1)
    assert si.fractures(per_crack, 10000, 1e-3, 0.1) == pytest.approx(1.0)
    assert si.fractures(0, 10000, 1e-3, 0.1) == 0


def test_durability_classes_of_dick_1994():
    assert [si.durability_class(v) for v in (10, 49.9, 50, 85, 85.1, 99)] == \
        ["low", "low", "medium", "medium", "high", "high"]


def write_case(run, frames, counts):
    """frames: {step: fragment IDs of disks 1..n}; counts rows (step, broken)."""
    text = ""
    for step, labels in frames.items():
        text += (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(labels)}\n"
                 "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                 "ITEM: ATOMS id radius c_fragments[1] c_fragments[2]\n")
        text += "".join(f"{i + 1} {R} {lab} 0\n" for i, lab in enumerate(labels))
    (run / "dump.0.fragments").write_text(text)
    rows = "".join(f"{s} 0 0 0 1 1 {400 - b} {b} 0 0 0\n" for s, b in counts)
    (run / "counts.0.txt").write_text("# fix ave/time\n# TimeStep ...\n" + rows)


def test_indices_of_a_lump_that_survives_wetting_and_crumbles_when_dried(tmp_path):
    """100 bonded disks plus 2 rattlers; paper times 0, 2, 4, 6, 8 s at steps 0..4
    (S = 4e6, dt = 5e-7). After cycle 1 a 36-disk piece has come off; after cycle 2 all
    are lone disks."""
    n = 100
    lump = [1] * n
    rattlers = [n + 1, n + 2]
    broken_piece = [1] * 64 + [65] * 36
    frames = {0: lump + rattlers, 1: lump + rattlers, 2: broken_piece + rattlers,
              3: broken_piece + rattlers, 4: list(range(1, n + 1)) + rattlers}
    write_case(tmp_path, frames, [(0, 0), (1, 3), (2, 30), (3, 40), (4, 400)])
    r = si.analyse(tmp_path, speedup=4e6, dt=5e-7)
    assert r["lump_disks"] == 100 and r["rattlers_left_out"] == 2
    d_spec = math.sqrt(n) * 2 * R
    assert r["specimen_equivalent_diameter_m"] == pytest.approx(d_spec)
    assert r["mesh_equivalent_m"] == pytest.approx(2e-3 * d_spec / si.D_LUMP)
    # the 36-disk piece (6 mm) is above the 0.6 mm mesh equivalent: nothing passes yet
    cycle1, cycle2 = r["slake_durability"]
    assert cycle1["Id_percent"] == pytest.approx(100.0)
    assert cycle1["heaviest_mass_fraction"] == pytest.approx(0.64)
    # lone 1 mm disks are above the 0.6 mm mesh equivalent but below the drum's 2 mm mesh
    assert cycle2["Id_percent"] == pytest.approx(100.0)
    assert cycle2["Id_percent_2mm_mesh"] == pytest.approx(0.0)
    # immersion: one piece, 3 broken bonds of 400 (one crack cuts 2.55): few fractures
    jar = r["jar_slake"]
    assert jar["fractures"] == pytest.approx(3 / (400 * 2 * 1e-3 / (math.pi * d_spec)))
    assert jar["I_J"] == 5
    # after the cycles: 100 pieces above the mesh equivalent, none is 90 %: many chips
    assert r["jar_slake_after_cycles"]["I_J"] == 2


def test_missing_snapshot_is_an_error(tmp_path):
    write_case(tmp_path, {0: [1, 1], 1: [1, 1]}, [(0, 0), (1, 0)])
    with pytest.raises(ValueError, match="no fragment snapshot at paper time 4.0 s"):
        si.analyse(tmp_path, speedup=4e6, dt=5e-7)
    with pytest.raises(FileNotFoundError, match="fragments_slaking.in"):
        si.analyse(tmp_path / "nothing", speedup=1.0)
