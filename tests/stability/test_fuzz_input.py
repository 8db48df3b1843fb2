"""Seeded fuzzing of the input lines of our styles: 250 random perturbations of valid lines
of pair_style (bond/linear, bond/history, bond/width and their settings), fix swell/shrink
(linear and table, and the table file itself), fix check/timestep/linear, form_bonds,
compute bond/stats and the property/global values our styles read. A perturbation drops,
repeats, swaps or garbles tokens, cuts the line, inserts a keyword of our styles, or puts
nan, inf, huge, tiny, negative or non-numbers in place of a token.

Each perturbed script (the valid base script of test_bad_input.py with one line changed)
must end either in a clean run (exit 0, the run finished, no NaN or inf in the thermo
output) or in an ERROR line with a non-zero exit: never a signal, an abort without
message or a hang (each run is under `timeout -s KILL`). Runs are independent processes
and mostly wait on MPI start-up, so they run 8 at a time.
"""
import random
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor

from slaking_tools import harness
from test_bad_input import BASE, DTCHECK, PAIR, SWELL

SEED = 15
CASES = 250
TIMEOUT = 30
TABLE = "0 0\n1e-5 -0.1\n2e-5 0\n"

PAIR_SETTINGS = PAIR + " bond_gap_tolerance 1e-5 envelope_slip off"
SWELL_FULL = ("fix sw all swell/shrink alpha_sw -0.1 T_sw 1 alpha_sh 0.1 T_sh 1 cycles 2 "
              "start 0 dwell_wet 1e-6 dwell_dry 1e-6 ramp 1e-3 density constant")
SWELL_TABLE = "fix sw all swell/shrink table curve.txt cycles 2"
PROPS = [f"fix {name} all property/global {name} peratomtypepair 1 {value}"
         for name, value in (("bondTensileStrength", "100.0"), ("bondShearStrength", "50.0"),
                             ("rollingWidthRatio", "0.1"), ("kn", "1e8"))]

# (line in BASE to replace, valid variant to perturb, tokens kept in front)
TARGETS = [(PAIR, PAIR, 1), (PAIR, PAIR_SETTINGS, 1), (SWELL, SWELL, 4), (SWELL, SWELL_FULL, 4),
           (SWELL, SWELL_TABLE, 4), (DTCHECK, DTCHECK, 4), ("form_bonds", "form_bonds", 1),
           ("compute bs all bond/stats", "compute bs all bond/stats", 4)]
TARGETS += [(p, p, 4) for p in PROPS]

VALUES = ["nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-308", "-1", "0", "-0", "1e30",
          "99999999999", "2147483648", "abc", "on", "off", "-", "1e", "0x10", "constant", "new",
          "1,5", "3.0.1", "\"", "${x}"]
KEYWORDS = ["alpha_sw", "T_sw", "alpha_sh", "T_sh", "cycles", "start", "dwell_wet",
            "dwell_dry", "ramp", "table", "mass", "density", "restart_schedule", "every",
            "warn_fraction", "error_fraction", "bond_gap_tolerance", "envelope_cutoff",
            "envelope_slip", "absolute_damping", "tangential_damping"]


def perturb(rng, tokens, keep):
    tokens = list(tokens)
    for _ in range(rng.choice((1, 1, 2))):
        if len(tokens) <= keep:
            tokens.append(rng.choice(KEYWORDS + VALUES))
            continue
        i = rng.randrange(keep, len(tokens))
        op = rng.choice(("drop", "repeat", "repeat_pair", "garble", "value", "value", "value",
                         "keyword", "cut", "swap"))
        if op == "drop":
            del tokens[i]
        elif op == "repeat":
            tokens.insert(i, tokens[i])
        elif op == "repeat_pair":
            tokens.extend(tokens[i:i + 2])
        elif op == "garble":
            tokens[i] = "".join(rng.choice("abe01.-+_/") for _ in range(rng.randint(1, 6)))
        elif op == "value":
            tokens[i] = rng.choice(VALUES)
        elif op == "keyword":
            tokens.insert(i, rng.choice(KEYWORDS))
        elif op == "cut":
            del tokens[i:]
        elif op == "swap" and i + 1 < len(tokens):
            tokens[i], tokens[i + 1] = tokens[i + 1], tokens[i]
    return tokens


def perturb_table(rng):
    rows = [line.split() for line in TABLE.splitlines()]
    r = rng.randrange(len(rows))
    c = rng.randrange(2)
    op = rng.choice(("value", "drop_row", "drop_value", "extra"))
    if op == "value":
        rows[r][c] = rng.choice(VALUES)
    elif op == "drop_row":
        del rows[r]
    elif op == "drop_value":
        del rows[r][c]
    else:
        rows[r].append(rng.choice(VALUES))
    return "\n".join(" ".join(row) for row in rows) + "\n"


def make_cases():
    rng = random.Random(SEED)
    cases = []
    for k in range(CASES):
        old, valid, keep = rng.choice(TARGETS)
        table = TABLE
        if valid == SWELL_TABLE and rng.random() < 0.5:
            table = perturb_table(rng)
            line = valid
        else:
            line = " ".join(perturb(rng, valid.split(), keep))
        assert old in BASE
        cases.append((k, line, BASE.replace(old, line, 1), table))
    return cases


def run_case(tmp_path, case):
    k, line, script, table = case
    folder = tmp_path / f"case{k:03d}"
    folder.mkdir()
    (folder / "in.test").write_text(script)
    (folder / "curve.txt").write_text(table)
    proc = subprocess.run(["timeout", "-s", "KILL", str(TIMEOUT), str(harness.OUR_BINARY),
                           "-echo", "screen", "-in", "in.test"], cwd=folder, env=harness.mpi_environment(),
                          text=True, errors="replace", stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    return k, line, table, proc.returncode, proc.stdout


def verdict(code, output):
    """'' if the outcome is a clean run or a clean error, else what went wrong."""
    if code in (-9, 137):
        return "hang (killed by the timeout)"
    if code < 0 or code > 128:
        return f"signal (exit {code})"
    for word in ("Segmentation", "terminate called", "bad_alloc", "core dumped"):
        if word in output:
            return word
    if code == 0:
        if "Loop time" not in output:
            return "exit 0 without finishing the run"
        for block in harness.parse_thermo(output):
            for name, column in block.items():
                if not all(abs(v) < float("inf") for v in column):
                    return f"non-finite {name} in a clean run"
        if re.search(r"\bnan\b|\binf\b", output.split("Setting up run")[-1], re.I):
            return "nan or inf printed in a clean run"
        return ""
    if not any(l.startswith("ERROR") for l in output.splitlines()):
        return f"exit {code} without an ERROR line"
    return ""


def test_fuzzed_input_lines_end_cleanly(tmp_path, liggghts_bin):
    cases = make_cases()
    assert len(cases) == CASES and len({c[1] + c[3] for c in cases}) > 0.8 * CASES
    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda c: run_case(tmp_path, c), cases))
    failures = []
    outcomes = {"clean run": 0, "error": 0}
    for k, line, table, code, output in results:
        problem = verdict(code, output)
        if problem:
            failures.append(f"case {k}: {problem}\n  line: {line}\n  table: {table!r}\n"
                            + output[-800:])
        outcomes["clean run" if code == 0 else "error"] += 1
    assert not failures, f"{len(failures)} of {CASES}:\n" + "\n".join(failures[:5])
    # the perturbations exercise both outcomes, most of them errors
    assert outcomes["error"] > CASES / 2 and outcomes["clean run"] > 10, outcomes
