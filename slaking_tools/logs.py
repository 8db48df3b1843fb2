"""What a LIGGGHTS log or screen output says: thermo blocks and "Loop time" lines."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_LOOP_TIME = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps"
                        r" with (\d+) atoms", re.MULTILINE)


@dataclass(frozen=True)
class LoopTime:
    """One `run` command's "Loop time of S on P procs for N steps with A atoms" line."""
    seconds: float
    procs: int
    steps: int
    atoms: int

    @property
    def seconds_per_step(self) -> float:
        return self.seconds / self.steps if self.steps else float("nan")


def loop_times(text: str) -> list:
    """Every Loop time line of the output, in order, as LoopTime."""
    return [LoopTime(float(s), int(p), int(n), int(a)) for s, p, n, a in _LOOP_TIME.findall(text)]


def last_loop_time(text: str) -> LoopTime:
    """The last run's LoopTime; an error (with the output's end) if there is none."""
    times = loop_times(text)
    if not times:
        raise ValueError("no 'Loop time' line in the output:\n" + text[-2000:])
    return times[-1]


def total_loop_time(text: str) -> LoopTime:
    """The runs of the output summed (a run split into chunks): seconds and steps added,
    procs and atoms of the last one."""
    times = loop_times(text)
    if not times:
        raise ValueError("no 'Loop time' line in the output:\n" + text[-2000:])
    return LoopTime(sum(t.seconds for t in times), times[-1].procs,
                    sum(t.steps for t in times), times[-1].atoms)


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
            # a block ends at its Loop time line, or at the next header if that line is lost
            while i < len(lines) and not lines[i].startswith("Loop time of "):
                parts = lines[i].split()
                if parts and parts[0] == "Step":
                    i -= 1
                    break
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


def read_log(path) -> list:
    """Every thermo block of a LIGGGHTS log or screen output file."""
    return parse_thermo(Path(path).read_text(errors="replace"))
