"""The README's usage block lists every option of every command, as the parsers define them.

Each `build/sortcheck COMMAND ...` entry of the block in "## Using it" (with its indented
continuation lines) is compared with `sortcheck COMMAND --help`: every long option the help
shows must be in the entry and every option in the entry must be in the help (--help itself
aside), so the README cannot fall behind the command line.

Usage: usage_test.py SORTCHECK SOURCE_DIR"""

import pathlib
import re
import subprocess
import sys

OPTION = re.compile(r"--[a-z][a-z0-9-]*")


def usage_block(readme):
    """{command: set of options} from the README's usage block."""
    text = readme.read_text()
    start = text.index("## Using it")
    block = text[text.index("```sh", start) + len("```sh"):]
    block = block[:block.index("```")]
    entries, current = {}, None
    for line in block.splitlines():
        match = re.match(r"build/sortcheck (\S+)", line)
        if match:
            current = match.group(1)
            entries.setdefault(current, set())
        if current is not None:
            entries[current].update(OPTION.findall(line))
    return entries


def help_options(sortcheck, command):
    shown = subprocess.run([sortcheck, command, "--help"], capture_output=True, text=True,
                           check=True).stdout
    options = set()
    for line in shown.splitlines():
        # Option lines start with "  -x," or "  --name"; the text after them is prose.
        match = re.match(r"\s+(?:-\w,)?(--[a-z][a-z0-9-]*)", line)
        if match:
            options.add(match.group(1))
    return options - {"--help"}


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    entries = usage_block(source / "README.md")
    failures = []
    for command, listed in sorted(entries.items()):
        if command.startswith("-"):  # --version
            continue
        shown = help_options(sortcheck, command)
        for option in sorted(shown - listed):
            failures.append(f"README usage: '{command}' lacks {option}")
        for option in sorted(listed - shown):
            failures.append(f"README usage: '{command}' lists {option}, which its help has not")
    commands = subprocess.run([sortcheck, "--help"], capture_output=True, text=True).stdout
    section = commands[commands.index("Subcommands:"):].split("\n\n")[0]
    for name in re.findall(r"^\s+(\w+)\s", section, re.MULTILINE):
        if name not in entries:
            failures.append(f"README usage: the command '{name}' is missing")
    for failure in failures:
        print(failure)
    print(f"{len(entries)} commands compared, {len(failures)} differences")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
