"""postprocess/corebox3d.py on synthetic core-box output with known answers (no LIGGGHTS,
seconds): the axial profile of lateral displacement, the end-to-middle ratios, broken bonds
found both by state and by absence, their location on the lateral surface, and the
linear-crack measure (a strip of broken bonds along the axis, against scattered ones).
Bonds come from the scene's text dump of (id1, id2, bond_state) per force-carrying pair."""

import numpy as np
import pytest

from slaking_tools.postprocess import corebox3d

R, L, D = 0.01, 0.06, 0.002


def core_spheres():
    """Spheres on a grid inside the core (axis z): rings of radius 0.25R..0.9R."""
    pts = []
    for z in np.arange(-L / 2 + D / 2, L / 2, D):
        pts.append([0.0, 0.0, z])
        for r, n in ((0.45 * R, 8), (R - D / 2, 24)):
            for k in range(n):
                t = 2 * np.pi * (k + 0.5) / n
                pts.append([r * np.cos(t), r * np.sin(t), z])
    return np.array(pts)


def write_dump(path, frames, radius):
    with open(path, "w") as f:
        for step, x in frames:
            f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(x)}\n"
                    "ITEM: BOX BOUNDS mm mm mm\n-1 1\n-1 1\n-1 1\n"
                    "ITEM: ATOMS id type x y z vx vy vz radius\n")
            for i, p in enumerate(x):
                f.write(f"{i + 1} 1 {p[0]} {p[1]} {p[2]} 0 0 0 {radius}\n")


def write_bonds(path, frames):
    """The scene's `dump local` of (id1, id2, bond_state): frames of (step, pairs, states)."""
    with open(path, "w") as f:
        for step, pairs, states in frames:
            f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(pairs)}\n"
                    "ITEM: BOX BOUNDS mm mm mm\n-1 1\n-1 1\n-1 1\n"
                    "ITEM: ENTRIES c_pairs[7] c_pairs[8] c_pairs[13] \n")
            for (a, b), s in zip(pairs, states):
                f.write(f"{a} {b} {int(s)} \n")


def neighbour_pairs(x):
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    a, b = np.nonzero(np.triu(d < 1.3 * D, 1))
    return [(int(i) + 1, int(j) + 1) for i, j in zip(a, b)]


def make_run(tmp_path, shift, broken):
    """shift(x) -> lateral displacement field; broken(pairs, x) -> final states (0 = gone)."""
    x0 = core_spheres()
    x1 = x0.copy()
    x1[:, 0] += shift(x0)
    write_dump(tmp_path / "dump.0.particles", [(0, x0), (1000, x1)], D / 2)
    pairs = neighbour_pairs(x0)
    states = broken(pairs, x0)
    kept = [(p, s) for p, s in zip(pairs, states) if s != 0]
    write_bonds(tmp_path / "bonds.0.txt", [(0, pairs, np.ones(len(pairs))),
                                           (1000, [p for p, _ in kept], [s for _, s in kept])])
    return pairs, states


def test_profile_finds_the_end_that_moves(tmp_path):
    # the hi-end fifth moves 1 mm sideways, the rest 0.1 mm
    shift = lambda x: np.where(x[:, 2] > 0.3 * L, 1e-3, 1e-4)  # noqa: E731
    make_run(tmp_path, shift, lambda pairs, x: np.ones(len(pairs)))
    r = corebox3d.analyse(tmp_path, R, L, n_bins=5, pictures=False)
    assert r["lateral_displacement_mean_m"] == pytest.approx([1e-4] * 4 + [1e-3])
    assert r["lateral_displacement_max_bin_z_m"] == pytest.approx(0.4 * L)
    assert r["ends"]["end_hi_over_middle"] == pytest.approx(10.0)
    assert r["ends"]["end_lo_over_middle"] == pytest.approx(1.0)
    assert r["bonds_broken"] == 0 and r["surface"]["broken_surface_bonds"] == 0
    assert not r["surface"]["linear_crack_along_axis"]


def surface_pair(x, p):
    mid = 0.5 * (x[p[0] - 1] + x[p[1] - 1])
    return np.hypot(mid[0], mid[1]) > R - D


def test_a_strip_of_broken_surface_bonds_is_a_linear_crack(tmp_path):
    def broken(pairs, x):
        # every surface bond whose midpoint lies within 30 deg of the top (+y) breaks: half
        # in tension (state 2), half separated (absent from the last dump)
        states = np.ones(len(pairs))
        for k, p in enumerate(pairs):
            mid = 0.5 * (x[p[0] - 1] + x[p[1] - 1])
            theta = np.degrees(np.arctan2(mid[1], mid[0]))
            if surface_pair(x, p) and abs(theta - 90) < 30:
                states[k] = 2 if k % 2 else 0
        return states
    pairs, states = make_run(tmp_path, lambda x: np.zeros(len(x)), broken)
    r = corebox3d.analyse(tmp_path, R, L, n_bins=6, pictures=True)
    assert r["bonds_broken"] == int(np.sum(states != 1)) > 0
    assert r["surface"]["broken_surface_bonds"] == r["bonds_broken"]
    assert r["surface"]["linear_crack_along_axis"]
    assert r["surface"]["strip_axial_coverage"] == 1.0
    assert 60.0 <= r["surface"]["strip_start_deg"] <= 90.0
    assert (tmp_path / "corebox_states.png").stat().st_size > 10000


def test_scattered_broken_bonds_are_no_linear_crack(tmp_path):
    rng = np.random.default_rng(3)
    def broken(pairs, x):  # noqa: E306
        return np.where(rng.random(len(pairs)) < 0.3, 0, 1)
    pairs, states = make_run(tmp_path, lambda x: np.zeros(len(x)), broken)
    r = corebox3d.analyse(tmp_path, R, L, n_bins=6, pictures=False)
    assert r["bonds_broken"] == int(np.sum(states == 0))
    n_surface = sum(1 for p, s in zip(pairs, states) if s == 0 and surface_pair(core_spheres(), p))
    assert r["surface"]["broken_surface_bonds"] == n_surface
    assert not r["surface"]["linear_crack_along_axis"]


def test_lost_particles_are_an_error(tmp_path):
    x0 = core_spheres()
    write_dump(tmp_path / "dump.0.particles", [(0, x0), (1000, x0[:-1])], D / 2)
    with pytest.raises(ValueError, match="lost"):
        corebox3d.analyse(tmp_path, R, L, pictures=False)


def test_missing_particles_allowed_are_counted_and_the_rest_measured(tmp_path):
    """A chain that deleted two spheres (delete_atoms): with allow_missing they are counted
    by id, and the profile is that of the others (the hi-end fifth moved 1 mm, the rest 0)."""
    x0 = core_spheres()
    x1 = x0.copy()
    x1[:, 0] += np.where(x0[:, 2] > 0.3 * L, 1e-3, 0.0)
    gone = [0, 5]  # ids 1 and 6
    keep = np.setdiff1d(np.arange(len(x0)), gone)
    write_dump(tmp_path / "dump.0.particles", [(0, x0)], D / 2)
    with open(tmp_path / "dump.0.particles", "a") as f:
        f.write(f"ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n{len(keep)}\n"
                "ITEM: BOX BOUNDS mm mm mm\n-1 1\n-1 1\n-1 1\n"
                "ITEM: ATOMS id type x y z vx vy vz radius\n")
        for i in keep:
            f.write(f"{i + 1} 1 {x1[i, 0]} {x1[i, 1]} {x1[i, 2]} 0 0 0 {D / 2}\n")
    pairs = neighbour_pairs(x0)
    # the bonds of the missing spheres are gone with them; none of the others broke
    kept = [p for p in pairs if p[0] not in (1, 6) and p[1] not in (1, 6)]
    write_bonds(tmp_path / "bonds.0.txt", [(0, pairs, np.ones(len(pairs))),
                                           (1000, kept, np.ones(len(kept)))])
    with pytest.raises(ValueError, match="2 of the first are missing"):
        corebox3d.analyse(tmp_path, R, L, n_bins=5, pictures=False)
    r = corebox3d.analyse(tmp_path, R, L, n_bins=5, pictures=False, allow_missing=True)
    assert r["missing_spheres"] == 2 and r["missing_sphere_ids"] == [1, 6]
    assert r["particles"] == len(x0) - 2
    assert r["bonds_broken"] == 0 and r["bonds_gone_with_missing_spheres"] == len(pairs) - len(kept) > 0
    assert r["lateral_displacement_mean_m"] == pytest.approx([0.0] * 4 + [1e-3], abs=1e-15)


def test_mismatched_bond_frames_are_an_error(tmp_path):
    make_run(tmp_path, lambda x: np.zeros(len(x)), lambda pairs, x: np.ones(len(pairs)))
    text = (tmp_path / "bonds.0.txt").read_text().replace("TIMESTEP\n1000", "TIMESTEP\n900")
    (tmp_path / "bonds.0.txt").write_text(text)
    with pytest.raises(ValueError, match="do not match"):
        corebox3d.analyse(tmp_path, R, L, pictures=False)


def test_spheres_thrown_out_of_the_box_are_counted_and_left_out_of_the_profile():
    # four spheres: one at rest in the core, one that moved 1 mm sideways, one thrown
    # 0.5 m up and one past an end wall; the profile's single bin sees only the first two
    initial = {"id": np.arange(4), "x": np.zeros((4, 3)), "radius": np.full(4, D / 2)}
    final = {"id": np.arange(4), "x": np.array([[0, 0, 0], [1e-3, 0, 0], [0, 0.5, 0],
                                                [0, 0, L / 2 + 1.5 * R]]), "radius": initial["radius"]}
    out = corebox3d.ejected(final, R, L)
    assert out.tolist() == [False, False, True, True]
    edges, mean_all, mean_surface, lateral = corebox3d.axial_profile(
        initial, final, L, 1, np.ones(4, bool), ~out)
    assert mean_all[0] == pytest.approx(0.5e-3)
    assert mean_surface[0] == pytest.approx(0.5e-3)


COUNTS_HEADER = ("# Time-averaged data for fix counts\n# TimeStep v_slake_time v_phase v_cycle "
                 "v_d_ratio v_d_measured v_bond_count v_broken_tension v_broken_shear "
                 "v_broken_swelling v_broken_shrinking v_f_end_lo v_f_end_hi v_eta_run\n")


def write_counts(path, rows):
    """rows of (step, d_ratio, f_end_lo, f_end_hi) in the scene's counts file layout."""
    with open(path, "w") as f:
        f.write(COUNTS_HEADER)
        for step, d, lo, hi in rows:
            f.write(f"{step} {step * 1e-7} 1 1 {d} {d} 100 0 0 0 0 {lo} {hi} 0\n")


def test_a_chain_runs_from_its_first_start_to_its_last_end_with_the_end_forces(tmp_path):
    """Tags 0,1 of a run resumed at step 1000: the initial state is tag 0's first frame and
    the final one tag 1's last (the 1 mm shift of the hi end appears only there); the end
    forces of both counts files are merged by step, tag 1's row winning at the repeated step
    1000 (the resumed job writes it again), so the peak, 9 kN at D/D_ini 1.02, is tag 1's;
    the picture is written."""
    make_run(tmp_path, lambda x: np.zeros(len(x)), lambda pairs, x: np.ones(len(pairs)))
    x0 = core_spheres()
    x2 = x0.copy()
    x2[:, 0] += np.where(x0[:, 2] > 0.3 * L, 1e-3, 0.0)
    write_dump(tmp_path / "dump.1.particles", [(1000, x0), (2000, x2)], D / 2)
    pairs = neighbour_pairs(x0)
    write_bonds(tmp_path / "bonds.1.txt", [(1000, pairs, np.ones(len(pairs))),
                                           (2000, pairs, np.ones(len(pairs)))])
    write_counts(tmp_path / "counts.0.txt", [(0, 1.0, 0, 0), (500, 1.01, 4e3, 4.1e3),
                                             (1000, 1.02, 1.2e4, 1.1e4)])
    write_counts(tmp_path / "counts.1.txt", [(1000, 1.02, 9e3, 8e3), (1500, 1.03, 2e3, 1e3),
                                             (2000, 1.04, 0, 0)])
    one = corebox3d.analyse(tmp_path, R, L, tag=1, n_bins=5, pictures=False)
    assert one["timesteps"] == [1000, 2000]
    r = corebox3d.analyse(tmp_path, R, L, tag="0,1", n_bins=5)
    assert r["timesteps"] == [0, 2000]
    assert r["lateral_displacement_mean_m"][-1] == pytest.approx(1e-3)
    assert r["end_force_peak"] == {"step": 1000, "d_ratio": 1.02, "f_end_lo_N": 9e3,
                                   "f_end_hi_N": 8e3}
    forces = corebox3d.read_end_forces(tmp_path)
    assert forces["step"].tolist() == [0, 500, 1000, 1500, 2000]
    assert (tmp_path / "corebox_end_forces.png").stat().st_size > 1000
