"""bench/bench_accuracy_cost_compression.py: its arithmetic on known answers, and the whole
study on a tiny specimen (8 x 16 mm, to 0.03 % strain; seconds), where LIGGGHTS' own
numbers (critical step, step count, bonds) must agree with the script's."""
import json
import math
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))
import bench_accuracy_cost_compression as bench  # noqa: E402


def test_critical_step_of_the_two_lightest_disks():
    # two 1 mm disks of 2600 kg/m3 per metre of thickness on kn = 1e8 N/m
    m = 2600 * math.pi * 0.5e-3 ** 2
    assert bench.critical_step([1e-3, 1e-3, 1.2e-3]) == pytest.approx(2 * math.sqrt(m / 2 / 1e8))
    # unequal pair: m_eff = m1 m2 / (m1 + m2), and the heavier disks do not matter
    m1, m2 = 2600 * math.pi * 0.4e-3 ** 2, 2600 * math.pi * 0.45e-3 ** 2
    assert bench.critical_step([1.2e-3, 0.9e-3, 0.8e-3]) == \
        pytest.approx(2 * math.sqrt(m1 * m2 / (m1 + m2) / 1e8))


def test_steps_and_output_interval():
    # 2.5 % of 40 mm at 2 x 5 mm/s = 0.1 s
    assert bench.steps_for(0.025, 0.04, 0.005, 2.5e-7) == 400_000
    # rows span the same strain whatever the speed and step, in multiples of 10 steps
    assert bench.output_interval(0.04, 0.005, 2.5e-7) == 400
    assert bench.output_interval(0.04, 0.04, 2.5e-7) == 50
    assert bench.output_interval(0.04, 0.04, 2e-6) == 10


def test_parse_log_adds_up_the_chunks_and_reads_the_loading_thermo():
    text = """    Step       ext_lo[1       ext_hi[1       ext_lo[2       ext_hi[2
       0 -3e-08    0.04 -1.7e-08    0.02
Loop time of 2.8e-07 on 2 procs for 0 steps with 844 atoms
    Step Time strain stress_k f_top f_bottom Atoms bond_cou dt_check dt_check KinEng CPULeft
       0 0 0 0 0 -0 844 1305 0.05 5.07e-06 2.3e-08 0
    7881 0.002 0.0005 20.2 405.8 405.5 844 1299 0.05 5.07e-06 7.2e-06 0
Loop time of 2.5 on 2 procs for 7881 steps with 844 atoms
Loop time of 1.5 on 2 procs for 100 steps with 843 atoms
"""
    log = bench.parse_log(text)
    assert log["loop_s"] == pytest.approx(4.0 + 2.8e-7)
    assert (log["procs"], log["steps"], log["atoms"]) == (2, 7981, 843)
    assert log["last_thermo"]["bonds_intact"] == 1299
    assert log["last_thermo"]["dt_over_dt_crit"] == 0.05 and log["last_thermo"]["step"] == 7881


def synthetic_runs():
    def run(ucs, strain, psteps, core_s=10.0):
        return {"ucs_kPa": ucs, "strain_at_peak": strain, "particle_steps": psteps,
                "core_s": core_s}
    return {"reference": run(200.0, 0.010, 1000),
            "v_platen=0.01": run(203.0, 0.011, 500),      # +1.5 %
            "v_platen=0.02": run(190.0, 0.012, 250),      # -5 %
            "dt_fraction=0.1": run(199.0, 0.010, 500),    # -0.5 %
            "dt_fraction=0.2": run(197.0, 0.010, 250),    # -1.5 %
            "damping_ratio=0.1": run(230.0, 0.010, 1000),
            "reference, 2 ranks": run(201.0, 0.0105, 1000, 20.0)}


def test_evaluate_gives_relative_errors_cost_ratios_and_the_noise_floor():
    runs = synthetic_runs()
    floor = bench.evaluate(runs)
    assert floor == pytest.approx({"ucs": 0.005, "strain_at_peak": 0.05})
    assert runs["v_platen=0.02"]["error_ucs"] == pytest.approx(-0.05)
    assert runs["v_platen=0.01"]["error_strain_at_peak"] == pytest.approx(0.1)
    assert runs["dt_fraction=0.2"]["cost_ratio"] == 0.25
    assert runs["reference, 2 ranks"]["particle_steps_per_core_s"] == 50.0


def test_recommend_takes_the_cheapest_value_within_the_limit():
    runs = synthetic_runs()
    knobs = {"v_platen": [0.01, 0.02], "dt_fraction": [0.1, 0.2], "damping_ratio": [0.1]}
    reference = {"v_platen": 0.005, "dt_fraction": 0.05, "damping_ratio": 0.05}
    floor = bench.evaluate(runs)
    best = bench.recommend(runs, floor, 0.02, knobs, reference)
    # v 0.02 is 5 % off; dt 0.2 is within 2 %; damping costs nothing, so it keeps the reference
    assert best == {"ucs_error_limit": 0.02,
                    "settings": {"v_platen": 0.01, "dt_fraction": 0.2, "damping_ratio": 0.05}}
    # a noise floor above the tolerance is the limit instead
    best = bench.recommend(runs, {"ucs": 0.06, "strain_at_peak": 0.0}, 0.02, knobs, reference)
    assert best["ucs_error_limit"] == 0.06 and best["settings"]["v_platen"] == 0.02


def test_core_hours_from_a_measured_rate():
    r = bench.core_hours(21129, 0.02, 0.2, 0.01, 5e-7, 3.6e6)
    assert r["steps"] == 400_000
    assert r["core_hours"] == pytest.approx(21129 * 4e5 / 3.6e6 / 3600)


def test_tiny_study_end_to_end(tmp_path, liggghts_bin, monkeypatch):
    """The whole knob study on an 8 x 16 mm specimen to 0.03 % strain."""
    monkeypatch.setattr(bench, "BIN", Path(liggghts_bin))
    out = tmp_path / "acc.json"
    bench.main(["--scale", "0.08", "--strain-max", "0.0003", "--jobs", "2",
                "--workdir", str(tmp_path / "work"), "--out", str(out)])
    series = json.loads(out.read_text())["knobs_s0.08"]
    runs = series["runs"]
    assert set(runs) >= {"reference", "reference, 2 ranks",
                         *(f"{k}={v}" for k, vs in bench.KNOBS.items() for v in vs)}
    for name, r in runs.items():
        d = str(r["settings"]["d_mean_mm"])
        # LIGGGHTS' check/timestep/linear finds the script's critical step and fraction
        assert r["dt_crit_reported"] == pytest.approx(series["dt_crit"][d], rel=1e-6), name
        assert r["dt_over_dt_crit_reported"] == pytest.approx(r["settings"]["dt_fraction"], rel=1e-6)
        assert r["atoms"] == r["atoms_initial"], name          # nothing lost
        assert r["bonds_formed"] > r["atoms"] / 2
        assert r["t_mu"] == pytest.approx(500.0 * r["settings"]["d_mean_mm"])
    ref = runs["reference"]
    assert ref["steps"] == bench.steps_for(0.0003, series["height_m"], 0.005,
                                           0.05 * series["dt_crit"]["1.0"])
    assert runs["d_mean_mm=0.7"]["atoms"] > ref["atoms"] > runs["d_mean_mm=1.4"]["atoms"]
    assert runs["v_platen=0.01"]["steps"] * 2 == pytest.approx(ref["steps"], abs=2)
    assert ref["error_ucs"] == 0.0 and runs["reference, 2 ranks"]["nprocs"] == 2
    assert (tmp_path / "acc.png").stat().st_size > 10_000
