"""Hard cases 3, 4 and 5: bond strength at its limits, and energy with and without damping,
on a free cubic lattice of bonded spheres (lattice_scenes.py)."""
import math

import numpy as np
import pytest

import lattice_scenes as ls


def assert_finite(block):
    for name, col in block.items():
        assert np.all(np.isfinite(col)), name


def test_cascade_breakage_releases_at_most_the_stored_energy(run_liggghts):
    """Hard case 3. A 4x4x4 lattice pre-stressed in compression (overlap 5 um per bond)
    with t_mu = c_mu = 1e-6 N: it springs apart and every bond breaks once its contact
    reaches tension. Invariants (no damping): kinetic energy, translational plus rotational,
    never exceeds the stored elastic energy E = n_bonds*kn*overlap^2/2; no particle is faster
    than sqrt(2E/m) (all of E in one particle); intact + broken = formed on every line; no
    atom is lost."""
    n, overlap = 4, 5e-6
    stored = ls.stored_energy(n, overlap)
    run = run_liggghts(ls.lattice_script(n=n, overlap=overlap, steps=1000, thermo=5))
    b = run.last_thermo()
    assert_finite(b)
    assert np.all(b["Atoms"] == n ** 3)
    assert b["bs[6]"][0] == ls.bond_count(n)
    assert np.all(b["bs[1]"] + b["bs[2]"] + b["bs[3]"] == b["bs[6]"])
    # everything breaks, early
    assert b["bs[1]"][-1] == 0
    assert b["bs[2]"][-1] + b["bs[3]"][-1] == ls.bond_count(n)
    assert b["Step"][np.nonzero(b["bs[1]"] == 0)[0][0]] <= 40   # measured 30
    energy = b["KinEng"] + b["erot"]
    assert energy.max() <= stored * (1 + 1e-9)
    assert b["vmax"].max() <= math.sqrt(2 * stored / ls.MASS)
    # the energy really is released: most of it ends as motion of the fragments
    assert energy[-1] > 0.5 * stored


def test_huge_strength_keeps_every_bond_and_bounds_the_energy(run_liggghts):
    """Hard case 4. The same pre-stressed lattice with t_mu = c_mu = 1e12 N: no bond breaks;
    the specimen oscillates as an elastic solid about its stress-free size. Invariants (no
    damping): KE + rotational KE <= E stored; no bond stretches or compresses more than
    sqrt(2E/kn) (one spring holding all of E); intact = formed throughout. (Before the fix
    in cohesion bond/linear, t_mu/kn = 1e4 m made the neighbour cutoff larger than the box
    and the run stopped with 'Cannot use neighbor bins'.)"""
    n, overlap = 4, 5e-6
    stored = ls.stored_energy(n, overlap)
    run = run_liggghts(ls.lattice_script(n=n, overlap=overlap, t_mu=1e12, c_mu=1e12,
                                         steps=2000, thermo=5))
    b = run.last_thermo()
    assert_finite(b)
    assert np.all(b["bs[1]"] == ls.bond_count(n))
    assert np.all(b["bs[2]"] + b["bs[3]"] == 0)
    energy = b["KinEng"] + b["erot"]
    assert energy.max() <= stored * (1 + 1e-9)
    bound = math.sqrt(2 * stored / ls.KN)
    assert b["dmax"].max() <= bound and b["dmin"].min() >= -bound
    # it really oscillates: bonds pass from compression into tension and back
    assert b["dmin"].min() < -0.5 * overlap and b["dmax"][-200:].max() > 0


def random_velocities(seed, speed):
    """Zero-momentum random velocities from position-seeded sines (the same for the same
    positions whatever the number of ranks)."""
    return (f"variable vxr atom {speed}*sin(7919*x+104729*y+1299709*z+{seed})\n"
            f"variable vyr atom {speed}*sin(15485863*x+32452843*y+49979687*z+{seed})\n"
            f"variable vzr atom {speed}*sin(67867967*x+86028121*y+104395301*z+{seed})\n"
            "velocity all set v_vxr v_vyr v_vzr\n"
            "velocity all zero linear\n")


def total_energy(run, every):
    """(steps, KE + rotational KE + spring energy of all bonds) at the dump steps."""
    b = run.last_thermo()
    frames = ls.read_local(run.workdir / "dump.bonds")
    steps = np.array(sorted(s for s in frames if s % every == 0))
    rows = {int(s): k for k, s in enumerate(b["Step"])}
    kinetic = np.array([b["KinEng"][rows[s]] + b["erot"][rows[s]] for s in steps])
    elastic = np.array([ls.elastic_energy(frames[s]) for s in steps])
    return steps, kinetic + elastic, kinetic, elastic


ENERGY_STEPS = 100000
DT_ENERGY = 0.05 * ls.critical_step()


def energy_script(gamman, steps=ENERGY_STEPS, every=1000):
    return ls.lattice_script(n=3, overlap=1e-7, t_mu=1e3, c_mu=1e3, steps=steps,
                             dt=DT_ENERGY, gamman=gamman, thermo=every, dump_every=every,
                             velocities=random_velocities(5, 0.05))


# relative; measured: the energy fluctuates by at most 1.24e-3 over 1e5 steps, the same in
# both halves (no drift): Verlet's O((omega*dt)^2) shadow-energy oscillation, omega*dt up to
# 0.25 for a particle held by 6 bonds at dt = 0.05 dt_crit of a pair
ENERGY_TOLERANCE = 2e-3
DRIFT_TOLERANCE = 2e-5   # measured 1.2e-6


def test_undamped_bonded_cluster_conserves_energy(run_liggghts):
    """Hard case 5a. A 3x3x3 bonded cluster (normal, shear and rolling springs, all elastic,
    no damping) set moving with random zero-momentum velocities: over 1e5 steps the total
    energy KE + rotational KE + sum of spring energies (normal Fn^2/2kn, shear kt*s^2/2,
    rolling M^2/2k_roll) stays within 0.2 % of its start, and no bond breaks."""
    every = 1000
    run = run_liggghts(energy_script(0.0, every=every))
    b = run.last_thermo()
    assert_finite(b)
    assert np.all(b["bs[1]"] == ls.bond_count(3))
    steps, energy, kinetic, elastic = total_energy(run, every)
    assert steps[-1] == ENERGY_STEPS
    e0 = energy[0]
    assert np.max(np.abs(energy / e0 - 1)) < ENERGY_TOLERANCE
    # no drift: the mean energy of the second half equals the first half's to well within
    # the fluctuation (DRIFT_TOLERANCE; a secular gain or loss shows as a shifted mean)
    first, second = np.array_split(energy / e0, 2)
    assert abs(second.mean() - first.mean()) < DRIFT_TOLERANCE
    # energy really moves between motion and springs (the test is not trivial)
    assert elastic.max() > 0.2 * e0 and kinetic.min() < 0.8 * e0
    assert b["erot"].max() > 0  # rotations and shear/rolling springs take part


def test_damped_bonded_cluster_never_gains_energy(run_liggghts):
    """Hard case 5b. The same cluster with normal damping: the total energy never rises
    above an earlier value by more than the integration fluctuation of the undamped run
    (ENERGY_TOLERANCE), and it decays."""
    every = 100
    run = run_liggghts(energy_script(2e4, steps=20000, every=every))
    steps, energy, _, _ = total_energy(run, every)
    e0 = energy[0]
    running_min = np.minimum.accumulate(energy)
    assert np.all(energy <= running_min + ENERGY_TOLERANCE * e0)
    assert energy[-1] < 0.5 * e0


@pytest.mark.long
def test_undamped_bonded_cluster_conserves_energy_1e7_steps(run_liggghts):
    """Long version of 5a: 1e7 steps, the same tolerance (no secular drift)."""
    every = 100000
    run = run_liggghts(energy_script(0.0, steps=10000000, every=every))
    _, energy, _, _ = total_energy(run, every)
    assert np.max(np.abs(energy / energy[0] - 1)) < ENERGY_TOLERANCE


@pytest.mark.parametrize("speed, moving_at_start, outcome", [
    (100.0, True, "broken"), (600.0, True, "error"), (600.0, False, "warning")])
def test_bond_is_never_lost_unseen_by_a_fast_separation(run_liggghts, speed, moving_at_start,
                                                         outcome):
    """A bonded pair (t_mu = 100 N, reach 1e-6 m; contact distance 5e-5 m past touch) pulled
    apart by fix move at `speed`, dt = 1e-7 s. Invariant: the bond never vanishes silently.
    At 100 m/s it is evaluated at a gap and counted as broken (intact + broken = formed).
    At 600 m/s one step (6e-5 m) carries the pair past the contact distance: if it moves at
    the start the bond model sees it coming and stops the run with an error; if fix move
    jumps it from rest (a kinematic jump no check can predict), compute bond/stats warns
    that the bond vanished."""
    import bond_scenes as sc
    script = sc.pair_script(sc.D * 0.999, 5, velocity=(speed, 0.0, 0.0))
    if moving_at_start:
        script = script.replace("fix mv a2 move", f"velocity a2 set {speed} 0 0\nfix mv a2 move")
    run = run_liggghts(script, check=False)
    if outcome == "error":
        assert run.returncode != 0
        message = run.error_message()
        assert "could leave the contact distance" in message and "Reduce the time step" in message
        return
    assert run.returncode == 0
    b = run.last_thermo()
    if outcome == "broken":
        assert b["bs[2]"][-1] == 1 and b["bs[1]"][-1] == 0
        assert np.all(b["bs[1]"] + b["bs[2]"] + b["bs[3]"] == b["bs[6]"])
        assert "WARNING" not in run.output
    else:
        assert b["bs[1]"][-1] + b["bs[2]"][-1] + b["bs[3]"][-1] == 0 and b["bs[6]"][-1] == 1
        assert "compute bond/stats bs: at step 2 intact 0 + broken 0 = 0 (before: 1)" in run.output


def test_a_kick_in_the_middle_of_a_run_still_stops_it(run_liggghts):
    """The step check fires within a run, not only at its set-up. t_mu = 4000 N: reach
    t_mu/kn = 4e-5 m, the contact distance factor 1.08 covers 8e-5 m. At step 5 fix move
    starts atom 2 at 300 m/s: that step opens a 2.9e-5 m gap, the bond holds (2,900 N <
    t_mu), and the next step's 3e-5 m would carry it past 8e-5 m. pair_loop bonded skips
    the checks only while its reach bound proves them (bond_reach_kernel.h: reach + 4 v dt
    below the covered distance); at 300 m/s it does not, and the check stops the run."""
    import bond_scenes as sc
    script = sc.pair_script(sc.D * 0.999, 10, t_mu=4000.0).replace(
        "fix mv a2 move linear 0.0 0.0 0.0",
        "variable kick equal (step>=5)*300\nfix mv a2 move variable NULL NULL NULL v_kick NULL NULL")
    run = run_liggghts(script, check=False)
    assert run.returncode != 0
    message = run.error_message()
    assert "(gap 2.9e-05 m) separates by 3e-05 m per step and could leave the contact " \
           "distance (8e-05 m, contact distance factor 1.08)" in message, message
