#!/usr/bin/python3
"""Runs docs/guide.md as a student would, and fails when the guide stops being true.

    guide_test.py --bipedsim build-rel/bipedsim --guide docs/guide.md [--keep DIR]

The guide's conventions (written at the top of docs/guide.md, for its editors):

* `<!-- file: NAME -->` on the line before a fenced block: the block is a file the student
  writes; it is written to NAME in a fresh folder, where every command runs.
* a fenced ```console block: lines `$ COMMAND` (continued by a trailing backslash) are run in
  order by /bin/sh in that folder, `bipedsim` being the binary under test; any exit code but 0
  fails, unless the command ends with a comment `# exits with N` (an error the guide shows on
  purpose), when exactly N is wanted. The other lines of the block are what the guide says the
  student sees: each must match
  a line of the command's output (stdout and stderr), in order, lines in between skipped.
  Text must be equal (blanks collapsed), numbers equal within 2 % (`--tolerance`), and `…`
  stands for any text (a wall time, a path).
* `<!-- expect: FILE SELECTOR OP VALUE -->` after a block: a figure the prose quotes, checked in
  FILE (relative to the folder) once every command above it has run.
    FILE.json   SELECTOR a dotted path into the JSON (`walk.steps`, `joints.knee.tracking_max_rad`)
    FILE.csv    SELECTOR ROW:COLUMN, ROW a row number from 0, `last`, or `COLUMN=VALUE` (the
                first row where that column has that value); or max:COLUMN, min:COLUMN
    any file    `exists` alone (FILE must exist)
  OP is `=` (numbers within the tolerance, or `= N ± T` / `± T%` for another one), `<`, `>`;
  VALUE a number, true, false, or a word compared as text.

Only the standard library: the CI's Debian python3 has nothing else.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

NUMBER = r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?"
NUMBER_RE = re.compile(NUMBER)
FILE_MARK = re.compile(r"^<!--\s*file:\s*(\S+)\s*-->\s*$")
EXPECT_MARK = re.compile(r"^<!--\s*expect:\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^(```+|~~~+)\s*([\w+-]*)")
EXIT_COMMENT = re.compile(r"#\s*exits with (\d+)\s*$")


class GuideError(Exception):
    """The guide itself is malformed (an unclosed block, a bad marker)."""


def parse_guide(text):
    """The guide's steps, in order: ('file', name, body, line), ('console', commands, line),
    ('expect', spec, line). commands: [(command, [expected output lines], line)]."""
    steps = []
    lines = text.split("\n")
    i = 0
    pending_file = None
    while i < len(lines):
        line = lines[i]
        fence = FENCE.match(line)
        if fence:
            marker, info = fence.group(1), fence.group(2)
            start = i
            body = []
            i += 1
            while i < len(lines) and not lines[i].startswith(marker):
                body.append(lines[i])
                i += 1
            if i == len(lines):
                raise GuideError(f"line {start + 1}: a fenced block that never closes")
            if pending_file is not None:
                steps.append(("file", pending_file, "\n".join(body) + "\n", start + 1))
                pending_file = None
            elif info == "console":
                steps.append(("console", parse_console(body, start + 2), start + 1))
            i += 1
            continue
        mark = FILE_MARK.match(line.strip())
        if mark:
            pending_file = mark.group(1)
        elif line.strip() and pending_file is not None:
            raise GuideError(f"line {i + 1}: <!-- file: {pending_file} --> is not followed by a block")
        mark = EXPECT_MARK.match(line.strip())
        if mark:
            steps.append(("expect", mark.group(1), i + 1))
        i += 1
    return steps


def parse_console(body, first_line):
    """[(command, expected lines, line)] of a console block's lines."""
    commands = []
    i = 0
    while i < len(body):
        line = body[i]
        if line.startswith("$ "):
            start = i
            command = line[2:]
            while command.endswith("\\") and i + 1 < len(body):
                i += 1
                command = command[:-1] + " " + body[i].strip()
            commands.append([command, [], first_line + start])
        elif line.strip():
            if not commands:
                raise GuideError(f"line {first_line + i}: output before any '$ ' command")
            commands[-1][1].append(line)
        i += 1
    return commands


def close(actual, expected, tolerance):
    return abs(actual - expected) <= tolerance * abs(expected) + 1e-12


def line_pattern(expected):
    """A regex for the shape of an expected line (numbers and `…` as groups), and its numbers."""
    parts = []
    numbers = []
    pos = 0
    for piece in re.finditer(NUMBER + r"|…|\s+", expected.strip()):
        parts.append(re.escape(expected.strip()[pos:piece.start()]))
        token = piece.group(0)
        if token == "…":
            parts.append(r".*?")
        elif token.isspace():
            parts.append(r"\s+")
        else:
            parts.append("(" + NUMBER + ")")
            numbers.append(float(token))
        pos = piece.end()
    parts.append(re.escape(expected.strip()[pos:]))
    return re.compile("".join(parts)), numbers


def match_output(output, expected_lines, tolerance):
    """The mismatches (text) between what the guide shows and what the command printed."""
    actual = [a.strip() for a in output.split("\n")]
    problems = []
    cursor = 0
    for expected in expected_lines:
        pattern, numbers = line_pattern(expected)
        found = None
        for k in range(cursor, len(actual)):
            shape = pattern.fullmatch(actual[k])
            if shape:
                found = k
                break
        if found is None:
            problems.append(f"the guide shows\n    {expected.strip()}\n  but no later output line has that shape")
            continue
        got = [float(g) for g in shape.groups()]
        wrong = [(e, g) for e, g in zip(numbers, got) if not close(g, e, tolerance)]
        if wrong:
            problems.append(f"the guide shows\n    {expected.strip()}\n  the command printed\n    {actual[found]}\n"
                            + "  numbers off by more than the tolerance: "
                            + ", ".join(f"{e:g} (got {g:g})" for e, g in wrong))
        cursor = found + 1
    return problems


def select_json(path, selector):
    with open(path) as f:
        node = json.load(f)
    keys = selector.split(".")
    while keys:
        if isinstance(node, list):
            node = node[int(keys.pop(0))]
            continue
        # A key may hold dots itself (optimize.json's "gait.landing_height_m"): the longest wins.
        for n in range(len(keys), 0, -1):
            key = ".".join(keys[:n])
            if isinstance(node, dict) and key in node:
                node = node[key]
                keys = keys[n:]
                break
        else:
            raise GuideError(f"{path}: no key '{keys[0]}' in '{selector}'")
    return node


def select_csv(path, selector):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    if not rows:
        raise GuideError(f"{path}: no rows")
    where, _, column = selector.rpartition(":")
    if column not in rows[0]:
        raise GuideError(f"{path}: no column '{column}' (it has {', '.join(rows[0])})")
    if where in ("max", "min"):
        values = [float(r[column]) for r in rows]
        return max(values) if where == "max" else min(values)
    if where == "last":
        row = rows[-1]
    elif "=" in where:
        key, _, value = where.partition("=")
        matching = [r for r in rows if key in r and close(float(r[key]), float(value), 1e-9)]
        if not matching:
            raise GuideError(f"{path}: no row with {key} = {value}")
        row = matching[0]
    else:
        row = rows[int(where)]
    value = row[column]
    return float(value) if NUMBER_RE.fullmatch(value) or value == "nan" else value


def check_expect(spec, folder, tolerance):
    """None when the figure holds, else what is wrong."""
    words = spec.split()
    path = os.path.join(folder, words[0])
    if words[1:] == ["exists"]:
        return None if os.path.exists(path) else f"{words[0]} does not exist"
    if len(words) < 4:
        raise GuideError(f"expect '{spec}': expected FILE SELECTOR OP VALUE")
    selector, op, value = words[1], words[2], words[3]
    if len(words) == 6 and words[4] == "±":
        tol_text = words[5]
        tolerance = (float(tol_text[:-1]) / 100 if tol_text.endswith("%")
                     else float(tol_text) / abs(float(value)))
    elif len(words) != 4:
        raise GuideError(f"expect '{spec}': expected FILE SELECTOR OP VALUE [± TOL]")
    if not os.path.exists(path):
        return f"{words[0]} does not exist"
    got = (select_json(path, selector) if path.endswith(".json") else select_csv(path, selector))
    if value in ("true", "false"):
        ok = op == "=" and got == (value == "true")
    elif NUMBER_RE.fullmatch(value):
        want = float(value)
        if not isinstance(got, (int, float)) or isinstance(got, bool) or math.isnan(got):
            ok = False
        elif op == "=":
            ok = close(got, want, tolerance)
        elif op == "<":
            ok = got < want
        elif op == ">":
            ok = got > want
        else:
            raise GuideError(f"expect '{spec}': unknown operator '{op}'")
    else:
        ok = op == "=" and str(got) == value
    return None if ok else f"{words[0]} {selector} is {got}, the guide says {op} {' '.join(words[3:])}"


def self_check():
    """The matcher must tell a stale figure from a true one, or the test could not fail."""
    assert not match_output("peak |torque|   24.1 N m\n", ["peak |torque| 24.1 N m"], 0.02)
    assert match_output("peak |torque|   25.0 N m\n", ["peak |torque| 24.1 N m"], 0.02)
    assert not match_output("run in 0.31 s wall (12x)\n", ["run in … wall (…)"], 0.02)
    assert match_output("other\n", ["peak 1"], 0.02)
    assert match_output("b 2\na 1\n", ["a 1", "b 2"], 0.02)  # in order


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bipedsim", required=True, help="the bipedsim binary under test")
    parser.add_argument("--guide", required=True, help="docs/guide.md")
    parser.add_argument("--tolerance", type=float, default=0.02, help="relative, for numbers")
    parser.add_argument("--keep", help="run in this folder (emptied first) and keep it")
    parser.add_argument("--timeout", type=float, default=300, help="seconds a command may take")
    args = parser.parse_args()
    self_check()

    with open(args.guide, encoding="utf-8") as f:
        steps = parse_guide(f.read())
    counts = {kind: sum(1 for s in steps if s[0] == kind) for kind in ("file", "console", "expect")}
    if min(counts.values()) == 0:
        raise GuideError(f"{args.guide}: found {counts}; a guide without files, commands or "
                         "figures to check tests nothing")

    if args.keep:
        shutil.rmtree(args.keep, ignore_errors=True)
        os.makedirs(args.keep)
        folder = os.path.abspath(args.keep)
    else:
        folder = tempfile.mkdtemp(prefix="bipedsim_guide_")
    # `bipedsim` in the guide's commands is the binary under test, found first on PATH.
    shim = os.path.join(folder, ".bin")
    os.makedirs(shim)
    os.symlink(os.path.abspath(args.bipedsim), os.path.join(shim, "bipedsim"))
    env = dict(os.environ, PATH=shim + os.pathsep + os.environ.get("PATH", ""))

    problems = []
    commands_run = 0
    started = time.monotonic()
    for step in steps:
        if step[0] == "file":
            _, name, body, line = step
            target = os.path.join(folder, name)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "w", encoding="utf-8") as f:
                f.write(body)
        elif step[0] == "console":
            for command, expected, line in step[1]:
                t0 = time.monotonic()
                done = subprocess.run(["/bin/sh", "-c", command], cwd=folder, env=env,
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      timeout=args.timeout)
                output = done.stdout.decode("utf-8", "replace")
                print(f"[{time.monotonic() - t0:6.2f} s] guide.md:{line}: $ {command}", flush=True)
                commands_run += 1
                wanted = EXIT_COMMENT.search(command)
                wanted_code = int(wanted.group(1)) if wanted else 0
                if done.returncode != wanted_code:
                    print(output)
                    for problem in problems:  # what went wrong before, too
                        print("FAIL " + problem)
                    print(f"FAIL guide.md:{line}: exit code {done.returncode}, the guide wants "
                          f"{wanted_code}: $ {command}")
                    return 1
                for problem in match_output(output, expected, args.tolerance):
                    problems.append(f"guide.md:{line}: $ {command}\n  {problem}")
        else:
            _, spec, line = step
            problem = check_expect(spec, folder, args.tolerance)
            if problem:
                problems.append(f"guide.md:{line}: <!-- expect: {spec} -->\n  {problem}")

    print(f"{counts['file']} files written, {commands_run} commands run, {counts['expect']} "
          f"figures checked in {time.monotonic() - started:.1f} s, in {folder}")
    for problem in problems:
        print("FAIL " + problem)
    if not args.keep and not problems:
        shutil.rmtree(folder, ignore_errors=True)
    return 1 if problems else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except GuideError as error:
        print(f"FAIL the guide: {error}")
        sys.exit(1)
