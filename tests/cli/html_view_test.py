"""`check --html` writes a viewer that a real browser renders without script errors: headless
Chromium (Debian's `chromium`, which scripts/install-deps.sh installs) loads each file at
each step's address (`#step=k`); its script draws every step, says nothing in #status when
all went well, and shows the step the address names. At a deadlock's last step the world
picture has every agent labelled with its Fig. 1 state, the groups boxed and the wait-for
cycle as arrows, and the chart has one band per step, the current one marked.

With SORTCHECK_FIGURES_DIR set, it also saves each counterexample's last step as a picture
there (html-*.png; docs/figures holds the committed ones).

Usage: html_view_test.py SORTCHECK SOURCE_DIR"""

import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile


def browse(browser, profile, url, *args):
    return subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                           "--hide-scrollbars", "--user-data-dir=" + str(profile), *args, url],
                          capture_output=True, text=True, timeout=120).stdout


def check_step(name, dom, trace, k):
    """The page at #step=k: drawn without error, showing step k as the trace has it."""
    steps = len(trace["steps"])
    assert 'data-rendered="%d"' % (steps + 1) in dom, f"{name} step {k}: not every step drawn"
    status = re.search(r'<div id="status">([^<]*)</div>', dom)
    assert status and status.group(1) == "", f"{name} step {k}: status {status and status.group(1)}"
    label = re.search(r'<span id="label">([^<]*)</span>', dom)
    assert label and label.group(1) == f"step {k} of {steps}", f"{name}: label {label and label.group(1)}"
    state = trace["initial"] if k == 0 else trace["steps"][k - 1]
    shown = sorted(re.findall(r'<text class="agent-label"[^>]*>([^<]*)</text>', dom))
    wanted = sorted(a["id"] + " " + a["phase"] + (" " + a["object"] if a["object"] else "")
                    for a in state["agents"])
    assert shown == wanted, f"{name} step {k}: agents shown {shown}, trace {wanted}"
    details = re.search(r'<div id="details">(.*?)</div>', dom, re.S).group(1)
    # Each decision once, with its rule: "r3 motion: at o1", never "r3 motion: motion: at o1".
    assert not re.search(r"(\w[\w-]*): \1:", details), f"{name} step {k}: a module twice\n{details}"
    current = re.findall(r'<rect class="step current" data-step="(\d+)"', dom)
    assert current == ([str(k)] if k > 0 else []), f"{name} step {k}: chart marks {current}"
    return state


def main():
    sortcheck, source = sys.argv[1], pathlib.Path(sys.argv[2])
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        sys.exit("chromium not found: scripts/install-deps.sh installs it")
    figures = os.environ.get("SORTCHECK_FIGURES_DIR")
    examples = source / "examples"
    cases = {
        "sync counterexample": ([examples / "paper-section4.toml"], 1),
        "async counterexample": ([examples / "paper-section4.toml", "--semantics", "async"], 1),
        "shortest finishing run": ([examples / "feasible-3-2.toml", "--strategy", "priority"], 0),
    }
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp)
        for name, (args, status) in cases.items():
            stem = name.replace(" ", "-")
            page, trace_file = out / (stem + ".html"), out / (stem + ".json")
            extra = ["--witness"] if status == 0 else []
            done = subprocess.run([sortcheck, "check", *map(str, args), "--html", str(page),
                                   "--trace-json", str(trace_file), "--quiet", *extra],
                                  capture_output=True, text=True)
            assert done.returncode == status, f"{name}: exit {done.returncode}\n{done.stderr}"
            trace = json.loads(trace_file.read_text())
            steps = len(trace["steps"])
            # Every step of the short runs, the ends of the long one.
            for k in (range(steps + 1) if steps <= 8 else (0, 1, steps)):
                dom = browse(browser, out / "profile", page.as_uri() + f"#step={k}", "--dump-dom")
                state = check_step(name, dom, trace, k)
            assert dom.count('<rect class="step') == steps, f"{name}: not a band per step"
            assert dom.count('class="message"') > 0, f"{name}: no message in the chart"
            if status == 1:
                # The §4 deadlock: two groups of two waiting, each finder's help held by the
                # other group, so r1 and r2 wait for each other.
                arrows = set(re.findall(r'class="wait-for"[^>]*data-from="(r\d)" data-to="(r\d)"', dom))
                wanted = {(w["agent"], w["on"]) for w in state["wait_for"]}
                assert arrows == wanted and {("r1", "r2"), ("r2", "r1")} <= arrows, \
                    f"{name}: wait-for arrows {sorted(arrows)}, trace {sorted(wanted)}"
                grid = re.search(r'<svg id="grid".*?</svg>', dom, re.S).group(0)
                assert grid.count('class="group waiting"') == 2, f"{name}: the groups are not boxed"
                if figures:
                    shot = pathlib.Path(figures) / f"html-deadlock-{args[-1] if len(args) > 1 else 'sync'}.png"
                    browse(browser, out / "profile", page.as_uri() + f"#step={steps}",
                           "--window-size=1500,1150", "--screenshot=" + str(shot))
            print(f"ok: {name}: {steps + 1} states drawn")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
