"""The numbers of the docs, checked against the commands beside them.

1. A command line in an indented block of README.md or docs/*.md, `build/sortcheck check ...`,
   followed on the next line by

       # expect: result=violated rule=stuck states=98164 depth=20

   is run (with --json --quiet added) and every KEY=VALUE compared with its JSON summary (a
   dotted KEY, such as audit.result, names a field of a field); a command taken in a loop or
   a pipe is not. `# expect (bench): ...` marks a run too long for the suite: it is listed,
   not run (bench/findings-expensive.sh runs those, through --all).
2. `scripts/findings.sh --check`, with this binary (SORTCHECK=...): every cheap table of
   docs/findings.md is regenerated from its commands and compared with the document, and
   every expensive one with its committed run under bench/results/. FINDINGS_TABLES=0 in
   the environment leaves this part out (for a slow build, such as the sanitizers').
3. Every section of docs/findings.md (a `##` or `###` heading up to the next heading) that
   gives a number (a digit sequence in prose or a table; headings, issue numbers, section
   references such as §4.3, file names, dates, commits and names such as r1, Fact 1 or
   Theorem 2 do not count) has a command: a line with `build/sortcheck `, `scripts/`,
   `bench/` or a test's name (`Suite.TestName`).

The test fails when a number printed in the docs and the output differ, so a change of the
model's semantics that moves a documented figure must move the document too.

Usage: findings_test.py SORTCHECK SOURCE_DIR [--all]  (--all runs the bench ones as well)."""

import json
import os
import pathlib
import re
import shlex
import subprocess
import sys
import time

EXPECT = re.compile(r"^\s*# expect( \(bench\))?: (.*)$")

HEADING = re.compile(r"^#{1,6} ")
COMMAND = re.compile(r"build/sortcheck |scripts/|bench/|\b[A-Z][A-Za-z0-9]+\.[A-Z][A-Za-z0-9]+\b")
NOT_A_FIGURE = [
    re.compile(r"<!--.*?-->"),                                          # markers
    re.compile(r"\bissues? \d+(?:(?:,| and) \d+)*", re.I),              # issue 22
    re.compile(r"\bitem \d+", re.I),
    re.compile(r"§\s?\d+(?:\.\d+)*"),                                   # §4.3
    re.compile(r"\b\d{4}-\d{2}-\d{2}\b"),                               # dates
    re.compile(r"\bcommits? [0-9a-f]{7,40}\b"),                         # commit c6f051f
    re.compile(r"\S*/\S*"),                                             # paths
    re.compile(r"[\w.-]+\.(?:toml|md|cpp|hpp|inc|py|sh|json|trace|dot|svg|png|csv|txt)\b"),
    re.compile(r"\b(?:Fact|Lemma|Theorem|Figure|strategy|step) \d+\b"),  # names in the paper
    re.compile(r"\b[A-Za-z_]+\d\w*"),                                   # r1, o2, fact1, n_i2
]
DIGITS = re.compile(r"\d+")


def expectations(source):
    """(file, line, command words, {key: value}, bench) for every marked command."""
    files = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    for path in files:
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            match = EXPECT.match(line)
            if not match:
                continue
            command = lines[i - 1].strip() if i > 0 else ""
            if not command.startswith("build/sortcheck check "):
                sys.exit(f"{path.name}:{i + 1}: '# expect' must follow a 'build/sortcheck check' line")
            pairs = dict(kv.split("=", 1) for kv in match.group(2).split())
            yield path.name, i + 1, shlex.split(command)[1:], pairs, bool(match.group(1))


def check_expectations(sortcheck, source, run_all, failures):
    checked = skipped = 0
    for name, line, words, expected, bench in expectations(source):
        if bench and not run_all:
            skipped += 1
            continue
        done = subprocess.run([sortcheck] + words + ["--json", "--quiet"], cwd=source,
                              capture_output=True, text=True)
        try:
            summary = json.loads(done.stdout.strip().splitlines()[-1])
        except (IndexError, json.JSONDecodeError):
            failures.append(f"{name}:{line}: no JSON summary (exit {done.returncode}): {done.stderr.strip()}")
            continue
        for key, want in expected.items():
            got = summary
            for part in key.split("."):  # audit.result: a field of a field
                got = got.get(part) if isinstance(got, dict) else None
            if str(got) != want:
                failures.append(f"{name}:{line}: {key} is {got}, the docs say {want}: "
                                f"build/sortcheck {' '.join(words)}")
        checked += 1
    return checked, skipped


def check_tables(sortcheck, source, failures):
    """scripts/findings.sh --check with this binary; its diff goes into the failure."""
    env = dict(os.environ, SORTCHECK=str(pathlib.Path(sortcheck).resolve()))
    done = subprocess.run(["bash", str(source / "scripts" / "findings.sh"), "--check"], cwd=source,
                          env=env, capture_output=True, text=True)
    if done.returncode != 0:
        failures.append(f"scripts/findings.sh --check exited {done.returncode}:\n"
                        f"{done.stdout.rstrip()}\n{done.stderr.rstrip()}")
    return len(re.findall(r"^<!-- findings\.sh: ", (source / "docs" / "findings.md").read_text(), re.M))


def sections(text):
    """(heading, heading's line number, body lines) of each section, the top one included."""
    heading, start, body = "(top of the page)", 1, []
    for number, line in enumerate(text.splitlines(), 1):
        if HEADING.match(line):
            yield heading, start, body
            heading, start, body = line, number, []
        else:
            body.append(line)
    yield heading, start, body


def figures(line):
    for pattern in NOT_A_FIGURE:
        line = pattern.sub(" ", line)
    return DIGITS.findall(line)


def check_numbers(source, failures):
    """Every section with a number has a command."""
    count = 0
    for heading, start, body in sections((source / "docs" / "findings.md").read_text()):
        count += 1
        numbers = [n for line in body for n in figures(line)]
        if numbers and not any(COMMAND.search(line) for line in body):
            failures.append(f"findings.md:{start}: the section '{heading}' gives numbers "
                            f"({', '.join(numbers[:5])}...) but no command that reproduces them")
    return count


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    run_all = "--all" in sys.argv[3:]
    failures = []
    start = time.monotonic()
    checked, skipped = check_expectations(sortcheck, source, run_all, failures)
    expect_seconds = time.monotonic() - start
    tables = 0
    if os.environ.get("FINDINGS_TABLES", "1") != "0":
        tables = check_tables(sortcheck, source, failures)
    table_seconds = time.monotonic() - start - expect_seconds
    section_count = check_numbers(source, failures)
    for f in failures:
        print(f)
    print(f"{checked} documented commands checked ({expect_seconds:.0f} s), {skipped} bench ones left to "
          f"bench/findings-expensive.sh; scripts/findings.sh --check over {tables} tables "
          f"({table_seconds:.0f} s); {section_count} sections of docs/findings.md checked for "
          f"numbers without a command; {len(failures)} differences, "
          f"{time.monotonic() - start:.0f} s in all")
    sys.exit(1 if failures or checked == 0 else 0)


if __name__ == "__main__":
    main()
