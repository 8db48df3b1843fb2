"""bench/bench_bond_list_floor.py: its arithmetic on known answers (no run)."""
import pytest

from slaking_tools.bench import bench_bond_list_floor as bench


def test_implied_loop_replaces_the_pair_compute_by_the_bond_list():
    # our loop 300 per particle-step, 200 of it the pair compute; stock 200; 1.5x stock's time
    liggghts = {"profile": {"instructions_per_particle_step": 300.,
                            "categories": {"pair_compute": {"per_particle_step": 200.}}},
                "stock": {"instructions_per_particle_step": 200.},
                "speed": {"time_over_stock_plain": {"median": 1.5}}}
    r = bench.implied(floor_per_bond=50., bonds=3, atoms=1, liggghts=liggghts)
    assert r["loop_instructions_per_particle_step"] == pytest.approx(100 + 150)
    assert r["loop_instructions_over_stock_plain"] == pytest.approx(1.25)
    # today 1.5x the time for 1.5x the instructions: stock's time per instruction
    assert r["loop_time_over_stock_plain"] == pytest.approx(
        {"at_stock_time_per_instruction": 1.25, "at_our_loop_time_per_instruction_today": 1.25})


def test_parts_split_the_loop_at_its_markers_and_add_the_kernels():
    source = ["int step_bonds() {", "  for (int b = 0; b < n; b++) {", "    // the kinematics at the contact point",
              "    dx;", "    SlakingBond::BondMemory m;", "    // the force along en plus the shear force",
              "    if (ROLLING) {", "    torque[3*i] += ti_x;", "  }", "  return broken;", "}"]
    # bond_pair_kernel.h: its lines before 'struct PairForces {' are the kinematics
    kernel = (bench.REPO / "src-liggghts-addons/bond_pair_kernel.h").read_text().splitlines()
    split = next(k for k, text in enumerate(kernel) if "struct PairForces {" in text)
    pair_counts = [0] * len(kernel)
    pair_counts[split - 1], pair_counts[split] = 100, 1000
    counts = {"/repo/bench/bond_list.h": [7, 1, 2, 3, 4, 5, 6, 8, 9, 10, 11],
              "/repo/src-liggghts-addons/bond_step_kernel.h": [20, 30],
              "/repo/src-liggghts-addons/bond_pair_kernel.h": pair_counts,
              "/repo/src-liggghts-addons/rolling_resistance_kernel.h": [40]}
    assert bench.parts_of(counts, source) == {
        "loop and the bond's indices": 1, "kinematics and damping": 2 + 3 + 100, "bond step": 4 + 50,
        "forces and torques on both atoms": 5 + 8 + 9 + 1000, "rolling": 6 + 40}
