"""The numbers of the docs, checked against the commands beside them.

A command line in an indented block of README.md or docs/*.md, `build/sortcheck check ...`,
followed on the next line by

    # expect: result=violated rule=stuck states=98164 depth=20

is run (with --json --quiet added) and every KEY=VALUE compared with its JSON summary (a
dotted KEY, such as audit.result, names a field of a field); a
command taken in a loop or a pipe is not. `# expect (bench): ...` marks a run too long for
the suite: it is listed, not run (bench/findings-expensive.sh runs those). The test fails
when a number printed in the docs and the output differ, so a change of the model's
semantics that moves a documented figure must move the document too.

Usage: findings_test.py SORTCHECK SOURCE_DIR [--all]  (--all runs the bench ones as well)."""

import json
import pathlib
import re
import shlex
import subprocess
import sys

EXPECT = re.compile(r"^\s*# expect( \(bench\))?: (.*)$")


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


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    run_all = "--all" in sys.argv[3:]
    checked = skipped = 0
    failures = []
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
    for f in failures:
        print(f)
    print(f"{checked} documented commands checked, {skipped} bench ones left to "
          f"bench/findings-expensive.sh, {len(failures)} differences")
    sys.exit(1 if failures or checked == 0 else 0)


if __name__ == "__main__":
    main()
