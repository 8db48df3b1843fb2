"""Runs a LIGGGHTS binary on an input script in a folder and parses what it printed.

    result = harness.run(script_text, workdir, nprocs=2, variables={"t_mu": 50})
    result.last_thermo()["c_bs[1]"]     # the last thermo block's columns
"""
from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from .logs import parse_thermo
from .mpi import mpi_environment, mpirun_prefix
from .paths import OUR_BINARY, REPO, STOCK_BINARY  # noqa: F401  (harness.REPO etc.)


@dataclass
class Run:
    """The outcome of one LIGGGHTS run."""
    returncode: int
    output: str
    workdir: Path
    thermo: list = field(default_factory=list)

    @property
    def log(self) -> str:
        return log_text(self.workdir, self.output)

    def last_thermo(self) -> dict:
        """Columns of the last thermo block, as numpy arrays."""
        if not self.thermo:
            raise AssertionError("the run printed no thermo output:\n" + self.output[-3000:])
        return self.thermo[-1]

    def error_message(self) -> str:
        """The text of the first ERROR line LIGGGHTS printed, or ''. Rank 0's log holds its
        ERROR lines too (patch 0008 writes Error::one's there): a line that mpirun's
        forwarding of the screen lost is still found."""
        for text in (self.output, self.log):
            for line in text.splitlines():
                if "ERROR" in line:
                    return line
        return ""


def log_text(workdir: Path, fallback: str) -> str:
    """The text of workdir's log.liggghts, or `fallback` if there is none."""
    path = Path(workdir) / "log.liggghts"
    return path.read_text(errors="replace") if path.exists() else fallback


def thermo_of_run(workdir: Path, screen: str) -> list:
    """The thermo blocks of rank 0's log.liggghts, or of the screen output if there is no
    log. Rank 0 writes the log itself; the screen output comes through mpirun, and a CI run's
    screen output of 2 ranks once parsed without its last thermo block."""
    return parse_thermo(log_text(workdir, screen))


def ensure_bench_tool(command: str) -> None:
    """Installs the benchmarks' Debian packages (scripts/install-deps.sh bench) when
    `command` (yade, perf) is not on PATH; stops with a message if it still is not."""
    if shutil.which(command):
        return
    subprocess.run(["bash", str(REPO / "scripts" / "install-deps.sh"), "bench"], check=False)
    if not shutil.which(command):
        raise SystemExit(f"{command} is not installed and 'scripts/install-deps.sh bench' "
                         "could not install it (Debian packages yade, linux-perf)")


def run(script: str, workdir: Path, nprocs: int = 1, binary: Path = OUR_BINARY,
        variables: dict | None = None, files: dict | None = None,
        timeout: float = 900, check: bool = True) -> Run:
    """Writes `script` to workdir/in.test (plus any `files`, name -> text) and runs it.

    With check=True a non-zero exit raises, showing the end of the output.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.test").write_text(script)
    for name, text in (files or {}).items():
        (workdir / name).write_text(text)
    cmd = mpirun_prefix(nprocs) + [str(binary), "-echo", "screen", "-in", "in.test"]
    for name, value in (variables or {}).items():
        cmd += ["-var", str(name), str(value)]
    (workdir / "log.liggghts").unlink(missing_ok=True)
    # stderr apart: mpirun may write it into the middle of a line of the ranks' stdout
    proc = subprocess.run(cmd, cwd=workdir, env=mpi_environment(), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, errors="replace", timeout=timeout,
                          stdin=subprocess.DEVNULL)
    result = Run(proc.returncode, proc.stdout + proc.stderr, workdir,
                 thermo_of_run(workdir, proc.stdout))
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} exited {proc.returncode} in {workdir}:\n"
                             + result.output[-4000:])
    return result
