"""fix escape/stop: particles that leave the region are stopped where the first check after
their exit finds them; the others move on untouched (seconds).

Three spheres fly apart in free space (no gravity, no contacts, boundary m m m): two stay in
the region, one leaves it at constant velocity. Known answers: a particle in free flight is at
x0 + v n dt after n steps; the one that leaves is stopped at the first step n that is a
multiple of `every` with x0 + v n dt outside, and stays there; the kinetic energy taken is
m v^2 / 2 + (2/5) m r^2 w^2 / 2 of that sphere.
"""
import math

import numpy as np
import pytest

from slaking_tools import scene

DT = 1e-5
RADIUS = 0.001
DENSITY = 2600.0
X0_OUT, V_OUT, W_OUT = 0.0, 3.0, 40.0   # the one that leaves: at x = 0, 3 m/s along x, spin
X0_IN, V_IN = -0.02, -0.5                # one that stays: it moves slower, away from the edge
EDGE = 0.05                              # the region's +x face


# what a fresh run and a resumed one both define
MODEL = f"""\
neighbor        0.0005 bin
neigh_modify    delay 0
{scene.contact_properties(kn=2000.0, kt=1500.0, gamman=5.0, gammat=5.0, mu=0.5)}pair_style      gran model hooke/stiffness tangential history
pair_coeff      * *
fix             integr all nve/sphere
timestep        {DT}
region          scene block -{EDGE} {EDGE} -{EDGE} {EDGE} -{EDGE} {EDGE} units box
"""


def script(fix_line, steps=4000, every=50):
    return scene.header(boundary="m m m") + scene.box((-0.1, -0.1, -0.1), (0.1, 0.1, 0.1)) + f"""\
create_atoms    1 single {X0_OUT} 0 0 units box
create_atoms    1 single {X0_IN} 0 0 units box
create_atoms    1 single 0 0.03 0 units box
set             group all diameter {2*RADIUS} density {DENSITY}
set             atom 1 vx {V_OUT} omegaz {W_OUT}
set             atom 2 vx {V_IN}
{MODEL}{fix_line}
dump            state all custom {every} dump.state id x vx omegaz
dump_modify     state sort id format "%d %.17g %.17g %.17g"
run             {steps}
"""


def last_frame(path):
    lines = path.read_text().splitlines()
    start = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    return np.array([[float(v) for v in line.split()] for line in lines[start + 1:start + 4]])


@pytest.mark.parametrize("every", [1, 50])
def test_the_particle_that_leaves_stops_at_the_first_check_outside(run_liggghts, every):
    steps = 4000
    result = run_liggghts(script(f"fix catch all escape/stop region scene every {every}",
                                 steps=steps, every=every) +
                          "variable held equal f_catch[1]\nvariable taken equal f_catch[2]\n"
                          "variable fastest equal f_catch[3]\n"
                          "print \"held ${held} taken ${taken} fastest ${fastest}\"\n")
    # the first check at or after the exit (x0 + v n dt > edge)
    n_exit = math.floor((EDGE - X0_OUT) / (V_OUT * DT)) + 1
    n_stop = math.ceil(n_exit / every) * every
    frame = last_frame(result.workdir / "dump.state")
    assert frame[0, 1] == pytest.approx(X0_OUT + V_OUT * n_stop * DT, rel=1e-12, abs=0)
    assert frame[0, 2] == 0.0 and frame[0, 3] == 0.0
    # the others fly on as without the fix
    assert frame[1, 1] == pytest.approx(X0_IN + V_IN * steps * DT, rel=1e-12, abs=0)
    assert frame[1, 2] == V_IN
    assert frame[2, 1] == 0.0
    mass = DENSITY * 4 / 3 * math.pi * RADIUS**3
    energy = 0.5 * mass * (V_OUT**2 + 0.4 * RADIUS**2 * W_OUT**2)
    line = next(l for l in result.output.splitlines() if l.startswith("held "))
    held, taken, fastest = (float(w) for w in line.split()[1::2])
    assert held == 1
    assert taken == pytest.approx(energy, rel=1e-12)
    assert fastest == pytest.approx(V_OUT, rel=1e-12)
    # said once, at the step it stopped
    said = [l for l in result.output.splitlines() if l.startswith("Fix escape/stop catch:")]
    assert len(said) == 1 and f"step {n_stop}:" in said[0] and "1 particles outside" in said[0]


def test_without_the_fix_the_particle_flies_on(run_liggghts):
    """The control: the same scene without the fix (the test above could not tell otherwise)."""
    result = run_liggghts(script(""))
    frame = last_frame(result.workdir / "dump.state")
    assert frame[0, 1] == pytest.approx(X0_OUT + V_OUT * 4000 * DT, rel=1e-12)
    assert frame[0, 2] == V_OUT


@pytest.mark.parametrize("nprocs", [1, 2])
def test_the_count_and_energy_are_the_whole_runs_on_any_rank_count(run_liggghts, nprocs):
    """The two that stay are moved out too: 2 held, their energies summed over the ranks."""
    fix = "fix catch all escape/stop region scene every 10"
    text = script(fix, steps=100).replace(f"set             atom 2 vx {V_IN}",
                                          "set             atom 2 vx -60\nset atom 3 vy 60")
    result = run_liggghts(text + "print \"held $(f_catch[1]) taken $(f_catch[2])\"\n",
                          nprocs=nprocs)
    mass = DENSITY * 4 / 3 * math.pi * RADIUS**3
    line = next(l for l in result.output.splitlines() if l.startswith("held "))
    held, taken = (float(w) for w in line.split()[1::2])
    assert held == 2   # atom 1 at 3 m/s stays inside for 100 steps; 2 and 3 leave
    assert taken == pytest.approx(2 * 0.5 * mass * 60.0**2, rel=1e-12)


@pytest.mark.parametrize("args, words", [
    ("", ["missing keyword region"]),
    ("region nowhere", ["region = nowhere", "no region has this ID"]),
    ("region scene every 0", ["every = 0", "an integer >= 1"]),
    ("region scene every 2.5", ["every = 2.5", "an integer >= 1"]),
    ("region scene speed 3", ["unknown keyword 'speed'", "region, every"]),
])
def test_bad_input_names_the_keyword_and_the_range(run_liggghts, args, words):
    result = run_liggghts(script(f"fix catch all escape/stop {args}", steps=10), check=False)
    assert result.returncode != 0
    message = result.error_message()
    for word in words:
        assert word in message, message


def test_a_resumed_run_stops_it_where_the_whole_run_does(run_liggghts):
    """Resumed at step 1655 (not a multiple of every = 50), 12 steps before the particle leaves:
    the checks stay on multiples of 50, so it is stopped at step 1700 as in the whole run (one
    that counted from the run's start would check at 1705)."""
    fix = "fix catch all escape/stop region scene every 50"
    whole = run_liggghts(script(fix, steps=2000), subdir="whole")
    first = run_liggghts(script(fix, steps=1655) + "write_restart half.restart\n", subdir="first")
    resumed = run_liggghts(scene.header() + f"""\
read_restart    {first.workdir / 'half.restart'}
{MODEL}{fix}
dump            state all custom 50 dump.state id x vx omegaz
dump_modify     state sort id format "%d %.17g %.17g %.17g"
run             345
""", subdir="resumed")
    a = last_frame(whole.workdir / "dump.state")
    b = last_frame(resumed.workdir / "dump.state")
    assert b[0, 2] == 0.0
    assert np.array_equal(a, b)
    said = [l for l in resumed.output.splitlines() if l.startswith("Fix escape/stop catch:")]
    assert len(said) == 1 and "step 1700:" in said[0]


def test_only_the_group_is_stopped(run_liggghts):
    """The fix's group without the particle that leaves: it flies on."""
    result = run_liggghts(script("group others id 2 3\n"
                                 "fix catch others escape/stop region scene every 50"))
    frame = last_frame(result.workdir / "dump.state")
    assert frame[0, 1] == pytest.approx(X0_OUT + V_OUT * 4000 * DT, rel=1e-12)
    assert frame[0, 2] == V_OUT
    assert not [l for l in result.output.splitlines() if l.startswith("Fix escape/stop")]
