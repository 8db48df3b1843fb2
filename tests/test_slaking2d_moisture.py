"""The 2D slaking scene with water from the surface (input-scripts/common/swell_moisture.in)
on a 10 mm specimen, sped up S = 4000 (4,000 steps): the bath follows the paper's cycles,
the mean diameter follows the mean water content exactly, bonds soften, and
postprocess/moisture2d.py turns the run into its picture."""
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "postprocess"))
import slaking2d  # noqa: E402

S = 4000.0


@pytest.fixture(scope="module")
def specimen(tmp_path_factory, liggghts_bin):
    spec = tmp_path_factory.mktemp("spec")
    subprocess.run([sys.executable, str(REPO / "input-scripts" / "specimen" / "prepare_specimen.py"),
                    "rect2d", "--width", "0.01", "--height", "0.01", "--workdir", str(spec),
                    "--liggghts", str(liggghts_bin)], check=True, capture_output=True)
    return spec / "specimen.data"


def test_water_from_the_surface_drives_swelling_and_softening(tmp_path, liggghts_bin, specimen):
    from slaking_tools import harness
    work = tmp_path / "slaking2d"
    work.mkdir()
    shutil.copytree(REPO / "input-scripts" / "common", tmp_path / "common")
    shutil.copy(specimen, work / "specimen.data")
    variables = {"speedup": S, "output_every": 100, "thermo_every": 500, "t_mu": 100,
                 "t_mu_wet": 10, "contact_file": "../common/contact_bond.in",
                 "swell_file": "../common/swell_moisture.in"}
    script = (REPO / "input-scripts" / "slaking2d" / "in.slaking2d").read_text()
    run = harness.run(script, work, binary=liggghts_bin, variables=variables)
    counts = slaking2d.read_counts(work)
    paper_time = counts["time"] * S
    phases = [int(p) for k, p in enumerate(counts["phase"]) if k == 0 or p != counts["phase"][k - 1]]
    assert phases == [1, 3, 1, 3, 5]
    # D/D_ini = 1 + 0.1 theta per particle: the means agree exactly
    assert counts["d_measured"] == pytest.approx(counts["d_ratio"], rel=1e-9)
    wet = counts["d_ratio"][np.argmin(np.abs(paper_time - 2.0))]
    dry = counts["d_ratio"][np.argmin(np.abs(paper_time - 4.0))]
    assert wet > 1.02 and dry < wet                     # it took up water, then lost some
    # every break is counted in one phase column (swelling, shrinking or other)
    broken = counts["broken_tension"][-1] + counts["broken_shear"][-1]
    assert broken > 0
    assert counts["broken_swelling"][-1] + counts["broken_shrinking"][-1] <= broken
    assert run.last_thermo()["Atoms"][0] == run.last_thermo()["Atoms"][-1]
    out = subprocess.run([sys.executable, str(REPO / "postprocess" / "moisture2d.py"), str(work),
                          "--speedup", str(S)], check=True, capture_output=True, text=True)
    assert (work / "water.png").exists() and "mean theta" in out.stdout
