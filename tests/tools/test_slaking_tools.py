"""slaking_tools, the one Python package of the tools: its parsers on known text, and that
every tool imports it from any working directory without reaching into tests/ and without
editing sys.path."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from slaking_tools import harness, logs, mpi, scene
from slaking_tools.paths import REPO

OUTPUT = """\
Step Time KinEng c_bs[1]
       0            0            0        17330
     100        5e-05    1.5e-07        17329
Loop time of 1.25 on 2 procs for 100 steps with 950 atoms

Step Time KinEng c_bs[1]
     100        5e-05    1.5e-07        17329
     300      0.00015    2.5e-07        17000
Loop time of 3.75 on 2 procs for 200 steps with 949 atoms
"""


def test_loop_times_each_run_and_summed():
    times = logs.loop_times(OUTPUT)
    assert times == [logs.LoopTime(1.25, 2, 100, 950), logs.LoopTime(3.75, 2, 200, 949)]
    assert logs.last_loop_time(OUTPUT).seconds_per_step == pytest.approx(3.75 / 200)
    total = logs.total_loop_time(OUTPUT)
    assert (total.seconds, total.steps, total.atoms) == (5.0, 300, 949)


def test_no_loop_time_is_an_error():
    with pytest.raises(ValueError, match="no 'Loop time' line"):
        logs.last_loop_time("ERROR: Illegal fix command\n")


def test_thermo_blocks():
    blocks = logs.parse_thermo(OUTPUT)
    assert len(blocks) == 2
    np.testing.assert_array_equal(blocks[1]["Step"], [100, 300])
    np.testing.assert_array_equal(blocks[1]["c_bs[1]"], [17329, 17000])


def test_a_block_whose_loop_time_line_is_lost_ends_at_the_next_header():
    """A line broken by foreign text must not hide the blocks after it."""
    broken = OUTPUT.replace("Loop time of 1.25", "[host:123] warning\nLoop tim", 1)
    blocks = logs.parse_thermo(broken)
    assert len(blocks) == 2
    np.testing.assert_array_equal(blocks[0]["Step"], [0, 100])
    np.testing.assert_array_equal(blocks[1]["c_bs[1]"], [17329, 17000])


def test_thermo_of_a_run_is_read_from_its_log_not_from_what_mpirun_forwarded(tmp_path):
    """The screen output lost its last block (as mpirun's forwarding once did); the log has it."""
    (tmp_path / "log.liggghts").write_text(OUTPUT)
    screen = OUTPUT[:OUTPUT.index("Loop time of 1.25")]
    assert len(harness.thermo_of_run(tmp_path, screen)) == 2
    (tmp_path / "log.liggghts").unlink()
    assert len(harness.thermo_of_run(tmp_path, screen)) == 1


def test_an_error_line_that_the_screen_lost_is_read_from_the_log(tmp_path):
    """A 2-rank run's screen output without its ERROR line (mpirun forwards it): rank 0's log
    has the line; without a log there is no message to find."""
    error = "ERROR: Fix swell/shrink: keyword 'ramp' = -1, but it must be >= 0 (fix.cpp:12)"
    screen = OUTPUT[:OUTPUT.index("Loop time of 1.25")]
    run = harness.Run(1, screen, tmp_path)
    assert run.error_message() == ""
    (tmp_path / "log.liggghts").write_text(screen + error + "\n")
    assert run.error_message() == error
    assert harness.Run(1, screen + "ERROR: on the screen\n", tmp_path).error_message() == (
        "ERROR: on the screen")


def test_mpi_environment_keeps_what_the_caller_set():
    env = mpi.mpi_environment({"OMPI_MCA_rmaps_base_oversubscribe": "0", "PATH": "/bin"})
    assert env["OMPI_MCA_rmaps_base_oversubscribe"] == "0"
    assert env["OMPI_ALLOW_RUN_AS_ROOT"] == "1" and env["PATH"] == "/bin"
    assert mpi.mpirun_prefix(1) == []
    assert mpi.mpirun_prefix(3)[1:] == ["-np", "3"]
    with pytest.raises(ValueError, match="nprocs = 0"):
        mpi.mpirun_prefix(0)


def test_scene_header_lines_in_order_and_only_those_given():
    assert scene.header() == ("units si\natom_style sphere\natom_modify map array\n"
                              "newton off\ncommunicate single vel yes\n")
    assert scene.header("granular", dimension=2, boundary="f f p", processors="* 1 1") == (
        "units si\natom_style granular\natom_modify map array\ndimension 2\nboundary f f p\n"
        "newton off\ncommunicate single vel yes\nprocessors * 1 1\n")
    assert scene.box((-0.01, 0, -1e-3), (0.01, 0.02, 1e-3), types=2) == (
        "region box block -0.01 0.01 0.0 0.02 -0.001 0.001 units box\ncreate_box 2 box\n")


def test_scene_header_makes_a_box_liggghts_accepts(run_liggghts):
    """A 2D box of two types from scene.header and scene.box: LIGGGHTS makes it as given."""
    run = run_liggghts(scene.header(dimension=2, boundary="f f p")
                       + scene.box((-0.01, -0.02, -5e-4), (0.01, 0.02, 5e-4), types=2)
                       + "create_atoms 2 single 0 0 0 units box\nset atom * diameter 1e-3 density 2600\n"
                       "atom_modify sort 0 0.0\nthermo_style custom step lx ly lz atoms\n"
                       "thermo_modify format float %.15g\nrun 0\n")
    row = run.last_thermo()  # an atom of type 2 exists: the box has two types
    assert (row["Lx"][0], row["Ly"][0], row["Lz"][0], row["Atoms"][0]) == (0.02, 0.04, 1e-3, 1)


def test_shell_takes_the_same_mpi_settings(tmp_path):
    """`eval "$(python3 -m slaking_tools.mpi)"` (scripts/demo.sh) exports OPEN_MPI_SETTINGS,
    keeping a value the shell already has."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("OMPI_")}
    env["OMPI_MCA_rmaps_base_oversubscribe"] = "0"
    out = subprocess.run(["bash", "-c", f'eval "$({sys.executable} -m slaking_tools.mpi)" && env'],
                         cwd=tmp_path, env=env, capture_output=True, text=True, check=True).stdout
    exported = dict(line.split("=", 1) for line in out.splitlines() if line.startswith("OMPI_"))
    assert exported == {**mpi.OPEN_MPI_SETTINGS, "OMPI_MCA_rmaps_base_oversubscribe": "0"}


TOOL_FOLDERS = ("bench", "postprocess", "input-scripts", "slaking_tools", "scripts")


def test_no_tool_imports_tests():
    offenders = []
    for folder in TOOL_FOLDERS:
        for path in (REPO / folder).rglob("*.py"):
            text = path.read_text()
            if re.search(r"sys\.path\.(insert|append)\(.*tests", text) or \
                    re.search(r"^\s*(import|from) (liggghts_harness|conftest|bond_scenes)\b", text, re.M):
                offenders.append(str(path.relative_to(REPO)))
    assert offenders == []


@pytest.mark.parametrize("script", ["postprocess/slaking2d.py", "postprocess/render2d.py",
                                    "postprocess/corebox3d.py", "postprocess/gallery.py",
                                    "postprocess/lab_tests.py", "postprocess/calibrate.py",
                                    "postprocess/vtk_picture.py",
                                    "bench/bench_throughput.py", "bench/bench_bond_law.py",
                                    "bench/bench_law_speed.py", "bench/bench_moisture.py",
                                    "bench/bench_case_profile.py",
                                    "input-scripts/specimen/prepare_specimen.py",
                                    "input-scripts/specimen/loose_packing.py",
                                    "input-scripts/brazilian2d/make_jaw_stl.py"])
def test_tools_run_from_any_folder(script, tmp_path):
    """--help from a folder outside the repository, with no PYTHONPATH: the imports resolve
    through the .pth file that scripts/install-deps.sh writes."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run([sys.executable, str(REPO / script), "--help"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60, env=env)
    assert proc.returncode == 0, proc.stderr
    assert "usage" in proc.stdout


def test_no_python_file_edits_sys_path():
    """The package is importable through pytest.ini and the .pth file of
    scripts/install-deps.sh; no file puts a folder on sys.path itself."""
    edit = re.compile(r"sys\.path\.(insert|append|extend)\(|sys\.path\s*(\+=|=[^=])")
    tracked = subprocess.run(["git", "ls-files", "*.py"], cwd=REPO, capture_output=True,
                             text=True, check=True).stdout.split()
    assert len(tracked) > 50
    offenders = [path for path in tracked if edit.search((REPO / path).read_text())]
    assert offenders == []


COMMAND_LINES = ("postprocess", "bench", "input-scripts/specimen")


def test_command_lines_only_call_the_package():
    """Every Python script in postprocess/, bench/ and input-scripts/specimen/ imports main()
    from the package and calls it: the code lives once, in slaking_tools."""
    thin = re.compile(r'^(#![^\n]*\n)?"""[^\n]*"""\nfrom (slaking_tools\.[\w.]+) import main\n\n'
                      r'if __name__ == "__main__":\n    raise SystemExit\(main\(\)\)\n$')
    scripts = [p for folder in COMMAND_LINES for p in sorted((REPO / folder).glob("*.py"))]
    assert len(scripts) >= 25
    for path in scripts:
        match = thin.match(path.read_text())
        assert match, f"{path.relative_to(REPO)} is not a thin command line"
        assert match.group(2).endswith("." + path.stem)
        assert (REPO / (match.group(2).replace(".", "/") + ".py")).exists()
