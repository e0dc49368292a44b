"""Every kind of JSON trace sortcheck writes validates against docs/schemas/trace.schema.json,
replays, and a trace with a step broken on purpose does not validate.

Usage: trace_schema_test.py SORTCHECK SOURCE_DIR  (run by ctest with Debian's python3 and
python3-jsonschema, which scripts/install-deps.sh installs)."""

import copy
import json
import pathlib
import subprocess
import sys
import tempfile

import jsonschema


def run(args, allowed=(0, 1)):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode not in allowed:
        sys.exit(f"{' '.join(args)}: exit {done.returncode}\n{done.stderr}")
    return done


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    schema = json.loads((source / "docs/schemas/trace.schema.json").read_text())
    jsonschema.Draft7Validator.check_schema(schema)
    examples = source / "examples"
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp)
        traces = {
            "sync counterexample": ["check", examples / "paper-section4.toml"],
            "sync latency 2": ["check", examples / "paper-section4.toml", "--latency", "2"],
            "async counterexample": ["check", examples / "paper-section4.toml", "--semantics", "async"],
            "detection, with monitors": ["check", examples / "paper-section4.toml", "--strategy",
                                         "detection", "--property", "theorem1,stuck", "--witness"],
            "witness": ["check", examples / "feasible-3-2.toml", "--strategy", "priority", "--witness"],
        }
        files = []
        for name, args in traces.items():
            file = out / (name.replace(" ", "-").replace(",", "") + ".json")
            run([sortcheck, *map(str, args), "--trace-json", str(file), "--quiet"])
            files.append((name, file))
        run([sortcheck, "simulate", str(examples / "paper-section4.toml"), "--runs", "1",
             "--out", str(out / "sim"), "--quiet"])
        files.append(("simulate", out / "sim" / "paper-section4.r0.base.trace.json"))
        for name, file in files:
            trace = json.loads(file.read_text())
            jsonschema.validate(trace, schema)
            assert trace["steps"], f"{name}: no steps"
            replayed = run([sortcheck, "replay", str(file)], allowed=(0,))
            assert "replay: ok" in replayed.stdout, f"{name}: {replayed.stdout}"
            print(f"ok: {name} ({len(trace['steps'])} steps)")
        # The schema can fail: a step without its actor, and an unknown phase.
        trace = json.loads(files[0][1].read_text())
        # A full trace must list agents and objects at every step; a compact one need not.
        stripped = copy.deepcopy(trace)
        del stripped["steps"][0]["agents"]
        try:
            jsonschema.validate(stripped, schema)
            sys.exit("a full trace without a step's agents validated")
        except jsonschema.ValidationError:
            pass
        stripped["detail"] = "compact"
        for step in stripped["steps"]:
            step.pop("agents", None)
            step.pop("objects", None)
        jsonschema.validate(stripped, schema)
        print("ok: full and compact detail")
        for breakage in ("actor", "phase"):
            broken = copy.deepcopy(trace)
            if breakage == "actor":
                del broken["steps"][0]["actor"]
            else:
                broken["steps"][-1]["agents"][0]["phase"] = "DANCING"
            what = {"actor": "a step without its actor", "phase": "an unknown phase"}[breakage]
            try:
                jsonschema.validate(broken, schema)
            except jsonschema.ValidationError:
                print(f"ok: {what} is refused")
            else:
                sys.exit(f"{what} validated")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
