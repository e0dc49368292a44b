"""The `--json` summaries validate against their schemas (docs/schemas/*-summary.schema.json):
check's (holds, violated, incomplete, approximate, audited, raced, `--strategy all`), sweep's
and simulate's; a summary with an unknown key or result does not.

Usage: summary_schema_test.py SORTCHECK SOURCE_DIR  (run by ctest with Debian's python3 and
python3-jsonschema, as trace_schema_test.py)."""

import json
import pathlib
import subprocess
import sys
import tempfile

import jsonschema


def summary(sortcheck, args, status):
    """The last line of `sortcheck ARGS --json --quiet`, which must exit with `status`."""
    done = subprocess.run([sortcheck, *map(str, args), "--json", "--quiet"], capture_output=True,
                          text=True)
    if done.returncode != status:
        sys.exit(f"{' '.join(map(str, args))}: exit {done.returncode}, not {status}\n{done.stderr}")
    return json.loads(done.stdout.splitlines()[-1])


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    schemas = {}
    for command in ("check", "sweep", "simulate"):
        schema = json.loads((source / f"docs/schemas/{command}-summary.schema.json").read_text())
        jsonschema.Draft7Validator.check_schema(schema)
        schemas[command] = schema
    section4, single = source / "examples/paper-section4.toml", source / "examples/single-large.toml"
    with tempfile.TemporaryDirectory() as tmp:
        runs = {
            "check, holds": (["check", single, "--strategy", "priority"], 0),
            "check, violated": (["check", section4], 1),
            "check, incomplete": (["check", single, "--semantics", "async", "--max-states", "5"], 3),
            "check, approximate": (["check", single, "--store", "bitstate", "--bits", "16"], 3),
            "check, audited": (["check", single, "--semantics", "async", "--audit"], 0),
            "check, raced": (["check", section4, "--threads", "2"], 1),
            "check, every set": (["check", section4, "--strategy", "all"], 1),
            "sweep": (["sweep", source / "examples/families/columns-3x3.toml", "--sample", "3",
                       "--out", pathlib.Path(tmp) / "sweep"], 1),
            "simulate": (["simulate", section4, "--runs", "3", "--strategy", "priority,feasible",
                          "--out", pathlib.Path(tmp) / "simulate"], 0),
        }
        summaries = {}
        for name, (args, status) in runs.items():
            got = summary(sortcheck, args, status)
            jsonschema.validate(got, schemas[args[0]])
            summaries[name] = got
            print(f"ok: {name}")
    assert len(summaries["check, every set"]["comparison"]) == 4, "--strategy all: not 4 sets"
    assert summaries["simulate"].get("paired"), "simulate: no paired comparison to validate"
    # The schemas can fail: a key they do not know, a result that is none of theirs.
    for name, command in (("check, violated", "check"), ("sweep", "sweep"),
                          ("simulate", "simulate")):
        for what, change in (("key", {"unknown": 1}), ("result", {"result": "maybe"})):
            if jsonschema.Draft7Validator(schemas[command]).is_valid({**summaries[name], **change}):
                sys.exit(f"{name} with an unknown {what} validated")
            print(f"ok: {name} with an unknown {what} is refused")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
