"""bench/bench_case_profile.py: its arithmetic and parsing on known answers (no run)."""
import pytest

from slaking_tools.bench import bench_case_profile as bench

LOG = """Fix swell/shrink swell: forced 53 neighbour list rebuilds in this run (252 in total) where growth plus motion since the last build reached half the skin
Loop time of 80 on 2 procs for 20000 steps with 10000 atoms, finish time Thu Dec 24 13:57:07 2026


Pair  time (%) = 60 (75)
Neigh time (%) = 0.4 (0.5)
Comm  time (%) = 8 (10)
Outpt time (%) = 0.8 (1)
Modfy time (%) = 8 (10)
Other time (%) = 2.8 (3.5)
Fix integrate nve/sphere time (%) = 4 (5)
Fix weight gravity time (%) = 2 (2.5)
Fix integrate nve/sphere time (%) = 4 (5)

Nlocal:    5000 ave 5010 max 4990 min
Neighbor list builds = 53
Dangerous builds = 0
"""


def test_window_log_gives_throughput_breakdown_and_builds():
    w = bench.parse_window(LOG)
    assert (w["loop_s"], w["steps"], w["atoms"], w["procs"]) == (80, 20000, 10000, 2)
    # 10,000 atoms x 20,000 steps in 80 s on 2 cores
    assert w["particle_steps_per_core_s"] == pytest.approx(1.25e6)
    assert {k: v["percent"] for k, v in w["breakdown"].items()} == \
        {"Pair": 75, "Neigh": 0.5, "Comm": 10, "Outpt": 1, "Modfy": 10, "Other": 3.5}
    # the fix lines LIGGGHTS prints twice are one entry each
    assert w["fixes"] == {"integrate (nve/sphere)": {"s": 4, "percent": 5},
                          "weight (gravity)": {"s": 2, "percent": 2.5}}
    assert (w["neighbour_builds"], w["forced_rebuilds"]) == (53, 53)


@pytest.mark.parametrize("symbol, dso, expected", [
    ("LIGGGHTS::ContactModels::CohesionModel<21>::bonded_close<2>", "liggghts",
     "pair: bond law, at a gap (bonded_close)"),
    ("LIGGGHTS::ContactModels::CohesionModel<21>::bonded_intersect<2>", "liggghts",
     "pair: bond law, touching (bonded_intersect)"),
    ("LIGGGHTS::PairStyles::Granular<LIGGGHTS::ContactModels::ContactModel<"
     "LIGGGHTS::ContactModels::GranStyle<1, 21, 21, 21, 0> > >::compute_force", "liggghts",
     "pair: loop"),
    ("LIGGGHTS::Walls::Granular<LIGGGHTS::ContactModels::ContactModel<"
     "LIGGGHTS::ContactModels::GranStyle<1, 21, 21, 21, 0> > >::compute_force", "liggghts",
     "fix wall/gran"),
    ("LAMMPS_NS::Neighbor::check_distance", "liggghts", "neighbour decide"),
    ("LAMMPS_NS::Neighbor::granular_bin_no_newton", "liggghts", "neighbour build"),
    ("LAMMPS_NS::FixSwellShrink::apply_diameters", "liggghts", "fix swell/shrink"),
    ("LAMMPS_NS::FixEnforce2D::post_force", "liggghts", "fix enforce2d"),
    ("0x00000000000878b5", "mca_btl_vader.so", "comm: MPI library"),
    ("opal_progress", "libopen-pal.so.40.30.2", "comm: MPI library"),
    ("0x0000000000004f94", "liggghts", "other"),
])
def test_symbols_fall_in_their_category(symbol, dso, expected):
    assert bench.category(symbol, False, dso) == expected


def test_kernel_samples_are_kernel():
    assert bench.category("finish_task_switch", True, "[kernel.kallsyms]") == "kernel"


def test_window_resumes_at_its_start_and_stops_after_its_steps():
    v = bench.window_vars("slaking2d", 20000, "w1")
    start = bench.CASES["slaking2d"]["window_start"]
    assert (v["start"], v["checkpoint_every"], v["stop_after"]) == ("resume", 20000, start + 20000)
    # the first swelling ends at T_sw / S / dt = 2 s / 20 / 5e-7 s = 200,000 steps: inside
    assert start < 200000 < start + 20000
    core = bench.CASES["corebox3d"]["window_start"]
    # the core box's at 1 s / 20 / 2e-7 s = 250,000 steps
    assert core < 250000 < core + 20000


def test_pair_loop_gives_the_windows_a_contact_file_with_the_keyword(tmp_path):
    """--pair-loop: the window's vars point the case at a copy of the paper's contact file
    whose pair_style carries the keyword (and only then: the default runs the case's own)."""
    assert "contact_file" not in bench.window_vars("corebox3d", 100, "w1")
    assert bench.window_vars("slaking2d", 100, "w1")["start"] == "resume"
    v = bench.window_vars("corebox3d", 100, "w1", "bitwise")
    assert v["contact_file"] == "../contact_bond_bitwise.in"
    run = tmp_path / "case" / "run"
    run.mkdir(parents=True)
    bench.contact_file_on_loop(run, "bitwise")
    text = (run / v["contact_file"]).read_text()
    style = text[text.index("pair_style"):text.index("pair_coeff")]
    assert style.rstrip().endswith("bond_gap_tolerance ${bond_gap_tolerance} pair_loop bitwise")
    original = (bench.REPO / "input-scripts/common/contact_bond.in").read_text()
    assert text.replace(" pair_loop bitwise", "") == original
