// `sortcheck explore` in a real browser: headless Chromium driven by puppeteer-core.
// Starts the explorer on the §4 example, clicks from the initial state to the deadlock along
// the action path `check` prints (each click on the action listed with the trace's text for
// that step), checks the state shown against check's JSON trace, walks back and forward
// through the history, runs "check from here", opens the saved trace by its URL and by
// --trace, and saves screenshots (explorer-*.png); then steers check's --html viewer of the
// same run by keys, by its address and by a click on its chart.
//
// Usage: node explore_browser_test.js SORTCHECK SOURCE_DIR NPM_DIR FIGURES_DIR
// (explore_browser_test.sh installs puppeteer-core into NPM_DIR first).

"use strict";
const { spawn, spawnSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");

const [sortcheck, source, npmDir, figures] = process.argv.slice(2).map((a) => path.resolve(a));
const puppeteer = require(path.join(npmDir, "node_modules", "puppeteer-core"));
const chromium = process.env.SORTCHECK_CHROMIUM || "/usr/bin/chromium";
// Run in the source directory, so that the page (and the screenshots) name the example as
// examples/paper-section4.toml.
const scenario = path.join("examples", "paper-section4.toml");
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), "sortcheck-explore-"));

function assert(cond, what) {
  if (!cond) throw new Error("failed: " + what);
}

// check's counterexample: the JSON trace and the action path of the readable one.
function checked() {
  const trace = path.join(tmp, "t.json");
  const run = spawnSync(sortcheck, ["check", scenario, "--trace-json", trace, "--quiet"],
                        { encoding: "utf8", cwd: source });
  assert(run.status === 1, "check exits 1 on the §4 example, got " + run.status + run.stderr);
  const m = run.stdout.match(/action path: ([0-9/]+)/);
  assert(m, "check prints the action path");
  return { file: trace, trace: JSON.parse(fs.readFileSync(trace, "utf8")), path: m[1] };
}

// check's --html viewer of the same counterexample: the keys, a click on the chart and the
// address (#step=k) move through the steps together.
async function viewer(browser, errors) {
  const file = path.join(tmp, "run.html");
  const run = spawnSync(sortcheck, ["check", scenario, "--html", file, "--quiet"],
                        { encoding: "utf8", cwd: source });
  assert(run.status === 1, "check --html exits 1 on the §4 example, got " + run.status);
  const page = await browser.newPage();
  page.on("pageerror", (e) => errors.push(e.message));
  await page.setViewport({ width: 1280, height: 900 });
  await page.goto("file://" + file + "#step=2");
  const steps = await page.evaluate(() => states.length - 1);
  const at = async (k, how) => {
    const label = await page.$eval("#label", (e) => e.textContent);
    assert(label === "step " + k + " of " + steps, how + ": shows '" + label + "'");
    assert(page.url().endsWith("#step=" + k), how + ": the address is " + page.url());
    const marked = await page.$$eval("#msc rect.step.current", (r) => r.map((b) => b.dataset.step));
    assert(JSON.stringify(marked) === JSON.stringify(k > 0 ? [String(k)] : []),
           how + ": the chart marks " + marked);
  };
  await at(2, "#step=2");
  await page.keyboard.press("ArrowRight");
  await at(3, "the right arrow key");
  await page.keyboard.press("End");
  await at(steps, "End");
  await page.keyboard.press("Home");
  await at(0, "Home");
  await (await page.$('#msc rect.step[data-step="4"]')).click();
  await at(4, "a click on the chart's row of step 4");
  await page.close();
}

// Starts the explorer; resolves with its process and address once it prints it.
function serve(args) {
  return new Promise((resolve, reject) => {
    const child = spawn(sortcheck, ["explore", scenario, "--port", "0", ...args],
                        { stdio: ["ignore", "pipe", "inherit"], cwd: source });
    let out = "";
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/explorer on (http:\/\/127\.0\.0\.1:[0-9]+\/)\n/);
      if (m) resolve({ child, url: m[1] });
    });
    child.on("exit", (code) => reject(new Error("explore exited " + code + ": " + out)));
  });
}

// Stops the explorer as Ctrl-C would; it must exit 0.
function stop(server) {
  return new Promise((resolve, reject) => {
    server.child.removeAllListeners("exit");
    server.child.on("exit", (code, signal) =>
      code === 0 ? resolve() : reject(new Error("explore ended " + (code ?? signal) + " on SIGINT")));
    server.child.kill("SIGINT");
  });
}

async function shownPath(page, expected) {
  await page.waitForFunction((p) => document.body.dataset.path === p, { timeout: 30000 }, expected);
}

// The world the page shows, read from the SVG's labels and the lists.
async function shown(page) {
  return page.evaluate(() => ({
    agents: [...document.querySelectorAll("text.agent-label")].map((t) => t.textContent).sort(),
    objects: [...document.querySelectorAll("text.object-label")].map((t) => t.textContent).sort(),
    inFlight: document.getElementById("in-flight").textContent,
    verdicts: Object.fromEntries([...document.querySelectorAll("#verdicts tr[data-property]")]
      .map((r) => [r.dataset.property, r.dataset.verdict])),
  }));
}

// What the page should show for a trace's state (initial or a step).
function expected(state) {
  return {
    agents: state.agents.map((a) => a.id + " " + a.phase + (a.object ? " " + a.object : "")).sort(),
    objects: state.objects.map((o) => o.id + " n=" + o.needs +
      (o.status === "unfound" ? "" : " " + o.status)).sort(),
    inFlight: state.in_flight.length
      ? state.in_flight.map((m) => m.text + " " + m.from + "->" + m.to).join("\n") : "none",
  };
}

function same(actual, wanted, where) {
  for (const k of ["agents", "objects", "inFlight"])
    assert(JSON.stringify(actual[k]) === JSON.stringify(wanted[k]),
           where + ": " + k + " shown " + JSON.stringify(actual[k]) + ", trace " +
           JSON.stringify(wanted[k]));
}

async function main() {
  fs.mkdirSync(figures, { recursive: true });
  const cex = checked();
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  const errors = [];
  const server = await serve([]);
  try {
    const page = await browser.newPage();
    page.on("pageerror", (e) => errors.push(e.message));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("request", (r) => {
      if (!r.url().startsWith(server.url)) errors.push("a request outside the explorer: " + r.url());
    });
    await page.setViewport({ width: 1280, height: 900 });
    await page.goto(server.url);
    await shownPath(page, "0");
    same(await shown(page), expected(cex.trace.initial), "initial state");
    await page.screenshot({ path: path.join(figures, "explorer-initial.png"), fullPage: true });

    // Click along the trace: for each step, the action whose label is the step's text.
    let at = "0";
    for (const [i, step] of cex.trace.steps.entries()) {
      const index = await page.$$eval("button.action", (buttons, text) => {
        const b = buttons.find((x) => x.textContent.replace(/^[0-9]+: /, "") === text);
        return b ? b.dataset.index : null;
      }, step.text);
      assert(index !== null, "step " + (i + 1) + ": no action labelled '" + step.text + "'");
      await page.click(`button.action[data-index="${index}"]`);
      at += "/" + index;
      await shownPath(page, at);
      same(await shown(page), expected(step), "step " + (i + 1));
    }
    assert(at === cex.path, "the clicked path " + at + " is check's " + cex.path);
    const last = await shown(page);
    assert(last.agents.every((a) => /^r[0-9]+ I?-?WAITING( |$)/.test(a)), "every agent (I-)WAITING: " + last.agents);
    assert(last.verdicts.stuck === "fails", "stuck fails at the deadlock: " + JSON.stringify(last.verdicts));
    assert(page.url().endsWith("#path=" + cex.path), "the URL names the state: " + page.url());
    await page.screenshot({ path: path.join(figures, "explorer-deadlock.png"), fullPage: true });

    // Back and forward walk the history of clicks.
    const previous = cex.path.split("/").slice(0, -1).join("/");
    await page.goBack();
    await shownPath(page, previous);
    await page.goForward();
    await shownPath(page, cex.path);

    // "check from here" from the initial state: it jumps to check's counterexample.
    await page.click("#initial");
    await shownPath(page, "0");
    await page.click("#check");
    await page.waitForFunction(() => document.body.dataset.check !== undefined, { timeout: 60000 });
    const verdict = await page.evaluate(() => document.body.dataset.check);
    assert(verdict === "violated", "check from here: " + verdict);
    await shownPath(page, cex.path);
    const status = await page.$eval("#check-status", (e) => e.textContent);
    assert(/time limit 30 s/.test(status) && /counterexample to stuck/.test(status), status);
    await page.screenshot({ path: path.join(figures, "explorer-check.png"), fullPage: true });

    // From a state halfway along it, the search starts there: the path shown extends that
    // state's, by a shortest counterexample from it (as long as the rest of check's).
    const steps = cex.path.split('/');
    const half = steps.slice(0, 1 + Math.floor((steps.length - 1) / 2)).join('/');
    await page.goto(server.url + '#path=' + half);
    await shownPath(page, half);
    await page.evaluate(() => {
      delete document.body.dataset.check;
    });
    await page.click('#check');
    await page.waitForFunction(() => document.body.dataset.check !== undefined, {timeout: 60000});
    const fromHere = await page.$eval('#check-status', (e) => e.textContent);
    assert(
        fromHere.startsWith('check from ' + half + ' ') &&
            new RegExp((steps.length - 1 - (half.split('/').length - 1)) + ' steps from here')
                .test(fromHere),
        fromHere);
    const extended = await page.evaluate(() => document.body.dataset.path);
    assert(
        extended.startsWith(half + '/') && extended.split('/').length === steps.length,
        'check from ' + half + ' shows ' + extended);

    // A shared link: the trace's path in the URL opens its state in a fresh page.
    const linked = await browser.newPage();
    linked.on("pageerror", (e) => errors.push(e.message));
    await linked.goto(server.url + "#path=" + cex.path);
    await shownPath(linked, cex.path);
    same(await shown(linked), expected(cex.trace.steps.at(-1)), "linked deadlock");
    // A bad path in the URL says what is wrong, in the page.
    await linked.goto(server.url + "?path=0/99");
    await linked.waitForFunction(() => document.body.dataset.error !== undefined, { timeout: 30000 });
    const error = await linked.$eval("#error", (e) => e.textContent);
    assert(/action path '0\/99'/.test(error), "a bad path is reported: " + error);
  } finally {
    await stop(server);
  }

  // --trace: the saved trace opens at its last state.
  const traced = await serve(["--trace", cex.file]);
  try {
    const page = await browser.newPage();
    page.on("pageerror", (e) => errors.push(e.message));
    await page.setViewport({ width: 1280, height: 900 });
    await page.goto(traced.url);
    await shownPath(page, cex.path);
    same(await shown(page), expected(cex.trace.steps.at(-1)), "--trace");
    await page.screenshot({ path: path.join(figures, "explorer-trace.png"), fullPage: true });
  } finally {
    await stop(traced);
  }
  await viewer(browser, errors);
  await browser.close();
  assert(errors.length === 0, "page errors: " + errors.join("; "));
  fs.rmSync(tmp, { recursive: true, force: true });
  console.log("ok: clicked " + cex.trace.steps.length + " steps to the §4 deadlock (" + cex.path +
              "), back/forward, check from here, the link and --trace, then the --html viewer by keys, address and chart; screenshots in " + figures);
  console.log("1 passed, 0 failed");
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
