"""`check --html` writes a viewer that a real browser renders without script errors: headless
Chromium (Debian's `chromium`, which scripts/install-deps.sh installs) loads each file, its
script draws every step, and the page says how many it rendered.

Usage: html_view_test.py SORTCHECK SOURCE_DIR"""

import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        sys.exit("chromium not found: scripts/install-deps.sh installs it")
    examples = source / "examples"
    cases = {
        "sync counterexample": ([examples / "paper-section4.toml"], 1),
        "async counterexample": ([examples / "paper-section4.toml", "--semantics", "async"], 1),
        "shortest finishing run": ([examples / "feasible-3-2.toml", "--strategy", "priority"], 0),
    }
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp)
        for name, (args, status) in cases.items():
            page = out / (name.replace(" ", "-") + ".html")
            trace = out / (name.replace(" ", "-") + ".json")
            extra = ["--witness"] if status == 0 else []
            done = subprocess.run([sortcheck, "check", *map(str, args), "--html", str(page),
                                   "--trace-json", str(trace), "--quiet", *extra],
                                  capture_output=True, text=True)
            assert done.returncode == status, f"{name}: exit {done.returncode}\n{done.stderr}"
            states = len(json.loads(trace.read_text())["steps"]) + 1
            dom = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                                  "--user-data-dir=" + str(out / "profile"), "--dump-dom",
                                  page.as_uri()],
                                 capture_output=True, text=True, timeout=120).stdout
            status_line = re.search(r'<div id="status">([^<]*)</div>', dom)
            assert status_line, f"{name}: no status in the rendered page"
            assert status_line.group(1) == f"rendered {states} states", \
                f"{name}: {status_line.group(1)}"
            agents = dom.count('<circle class="agent')
            assert agents >= 1, f"{name}: no agent drawn"
            assert dom.count('class="message"') > 0, f"{name}: no message in the chart"
            print(f"ok: {name}: rendered {states} states, {agents} agents drawn")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
