"""Hard case 6: particles leaving the domain through a fixed boundary.

Stock LIGGGHTS ignores lost atoms by default (thermo_modify lost ignore, thermo.cpp:123).
Our rule: a run must not silently lose particles, bonds or state. Invariants: when atoms
leave, compute bond/stats warns with the counts each time intact + broken or formed falls
(both only grow without losses), fix swell/shrink warns with the number of its particles
lost and the step, the numbers in the warnings equal the thermo columns; with thermo_modify lost
error the run stops with a non-zero exit at the first thermo output after the loss.
"""
import re

import numpy as np
import pytest

import lattice_scenes as ls

DT = 1.6e-8  # 0.1 of the critical step


def drifting_cluster(lost="ignore", steps=3000, post="", nprocs=1):
    """A bonded 3x3x3 lattice moving at 5 m/s towards the fixed boundary x = 0.01; its front
    layer (9 atoms, 21 bonds) crosses it after ~1250 steps. On 2 ranks the split plane y = 0
    runs through the cluster (its rows sit at y = -1 mm, -0.1 um and 1 mm)."""
    script = ls.lattice_script(n=3, overlap=1e-7, t_mu=1e3, c_mu=1e3, steps=steps, dt=DT,
                               thermo=100)
    script = script.replace("create_atoms 1 region block",
                            "create_atoms 1 region block\n"
                            "displace_atoms all move 0.0079 -0.001 -0.001 units box")
    script = script.replace("form_bonds\n", "form_bonds\nvelocity all set 5 0 0\n"
                            "fix sw all swell/shrink alpha_sw -0.001 T_sw 1 alpha_sh 0.001 T_sh 1\n")
    script = script.replace("lost error", f"lost {lost}")
    if nprocs == 2:
        script = script.replace("newton off\n", "newton off\nprocessors 1 2 1\n", 1)
    return script + post


def row_at(block, step):
    k = int(np.nonzero(block["Step"] == step)[0][0])
    return {name: col[k] for name, col in block.items()}


@pytest.mark.parametrize("nprocs", [1, 2])
def test_atoms_leaving_a_fixed_boundary_are_reported_loudly(run_liggghts, nprocs):
    run = run_liggghts(drifting_cluster(nprocs=nprocs), nprocs=nprocs)
    b = run.last_thermo()
    formed = ls.bond_count(3)
    assert b["Atoms"][0] == 27 and b["Atoms"][-1] == 18
    assert b["bs[1]"][0] == formed and b["bs[1]"][-1] == formed - 21
    assert np.all(b["bs[2]"] + b["bs[3]"] == 0)  # nothing broke: the bonds were lost
    # compute bond/stats: a warning when intact + broken or formed falls, with the counts
    warnings = re.findall(r"compute bond/stats bs: at step (\d+) intact (\d+) \+ broken (\d+) "
                          r"= (\d+) \(before: (\d+)\), formed (\d+) \(before: (\d+)\)",
                          run.output)
    assert len(warnings) == 1
    step, intact, broken, accounted, accounted_was, formed_now, formed_was = (
        int(v) for v in warnings[0])
    row = row_at(b, step)
    assert (intact, broken, formed_now) == (row["bs[1]"], row["bs[2]"] + row["bs[3]"],
                                            row["bs[6]"])
    assert (accounted_was, formed_was) == (formed, formed)
    assert accounted == formed - 21 and formed_now < formed
    # fix swell/shrink: its particles lost, with the count and the step
    lost = re.findall(r"Fix swell/shrink sw: (\d+) particles of its group were lost by step "
                      r"(\d+) \((\d+) left", run.output)
    assert len(lost) == 1
    n_lost, lost_step, left = (int(v) for v in lost[0])
    assert (n_lost, left) == (9, 18)
    assert row_at(b, (lost_step // 100 + 1) * 100)["Atoms"] == 18
    assert step >= lost_step


@pytest.mark.parametrize("nprocs", [1, 2])
def test_lost_error_stops_the_run(run_liggghts, nprocs):
    run = run_liggghts(drifting_cluster(lost="error", nprocs=nprocs), check=False,
                       nprocs=nprocs)
    assert run.returncode != 0
    assert "Lost atoms: 27 at the previous thermo output, current 18" in run.error_message()
    assert run.last_thermo()["Step"][-1] < 3000


def test_deleted_atoms_are_reported_at_the_next_run(run_liggghts):
    """delete_atoms between runs: the same warnings at the next run's setup. (With the
    default 'compress yes', delete_atoms renumbers the atoms, the contact histories no longer
    find their partners and the bonds of other atoms vanish too: the warning reports those.)"""
    post = ("region corner block 0.0075 0.0085 -0.0015 -0.0005 -0.0015 -0.0005 units box\n"
            "delete_atoms region corner compress no\nrun 10\n")
    run = run_liggghts(drifting_cluster(steps=100, post=post))
    assert re.search(r"Fix swell/shrink sw: 1 particles of its group were lost by step 100 "
                     r"\(26 left", run.output)
    # the corner atom held 3 bonds
    assert re.search(r"compute bond/stats bs: at step 100 intact 51 \+ broken 0 = 51 "
                     r"\(before: 54\), formed 51 \(before: 54\)", run.output)
