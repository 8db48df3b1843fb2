"""Runs a LIGGGHTS binary on an input script in a folder and parses what it wrote.

Used by the pytest fixtures in conftest.py, by bench/ and by postprocess/ tests.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
OUR_BINARY = Path(os.environ.get("SLAKING_LIGGGHTS", REPO / "build" / "liggghts"))
STOCK_BINARY = Path(os.environ.get("STOCK_LIGGGHTS", "/usr/bin/liggghts"))


def mpi_environment() -> dict:
    """Environment for mpirun: root is allowed, and ranks may share the 2 cores."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    # No shared-memory single-copy in containers without ptrace rights.
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    return env


@dataclass
class Run:
    """The outcome of one LIGGGHTS run."""
    returncode: int
    output: str
    workdir: Path
    thermo: list = field(default_factory=list)

    @property
    def log(self) -> str:
        path = self.workdir / "log.liggghts"
        return path.read_text(errors="replace") if path.exists() else self.output

    def last_thermo(self) -> dict:
        """Columns of the last thermo block, as numpy arrays."""
        if not self.thermo:
            raise AssertionError("the run printed no thermo output:\n" + self.output[-3000:])
        return self.thermo[-1]

    def error_message(self) -> str:
        """The text of the first ERROR line LIGGGHTS printed, or ''."""
        for line in self.output.splitlines():
            if "ERROR" in line:
                return line
        return ""


_THERMO_END = re.compile(r"^Loop time of ")


def parse_thermo(text: str) -> list:
    """Every thermo block of a LIGGGHTS log: a dict of column name -> numpy array."""
    blocks = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        words = lines[i].split()
        if words and words[0] == "Step":
            header = words
            rows = []
            i += 1
            while i < len(lines) and not _THERMO_END.match(lines[i]):
                parts = lines[i].split()
                if len(parts) == len(header):
                    try:
                        rows.append([float(p) for p in parts])
                    except ValueError:
                        pass
                i += 1
            data = np.array(rows, dtype=float).reshape(-1, len(header))
            blocks.append({name: data[:, k] for k, name in enumerate(header)})
        i += 1
    return blocks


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
    cmd = [str(binary), "-echo", "screen", "-in", "in.test"]
    for name, value in (variables or {}).items():
        cmd += ["-var", str(name), str(value)]
    env = mpi_environment()
    if nprocs > 1:
        cmd = [shutil.which("mpirun") or "mpirun", "-np", str(nprocs)] + cmd
    proc = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, errors="replace", timeout=timeout,
                          stdin=subprocess.DEVNULL)
    result = Run(proc.returncode, proc.stdout, workdir, parse_thermo(proc.stdout))
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} exited {proc.returncode} in {workdir}:\n"
                             + proc.stdout[-4000:])
    return result
