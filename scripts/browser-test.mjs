// Drives headless Chromium through the DevTools protocol (over --remote-debugging-pipe, so
// no WebSocket library is needed) to test a report.html like a person would: load it, move
// the slider to a move, toggle every layer, read what the page shows, save a screenshot.
//
// Usage: node scripts/browser-test.mjs CHROMIUM REPORT_HTML OPTIONS_JSON
// OPTIONS_JSON: {"move": 20, "expect": {"area": "43.242", "obstacles": "32.143",
//                "score": 101.665487, "plan": {"legs": 2, "tour": 4}}, "screenshot": "out.png", "bench": false,
//                "profile": "/tmp/dir", "width": 1400, "height": 850}
// Prints one "ok"/"FAIL" line per check and a final JSON line of measurements; exits 1 when
// a check failed.
import { spawn } from "node:child_process";
import { writeFileSync } from "node:fs";

const [browser, report, optionsText] = process.argv.slice(2);
const opt = JSON.parse(optionsText || "{}");
const width = opt.width || 1400, height = opt.height || 850;

const chrome = spawn(browser, [
  "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--disable-dev-shm-usage", "--hide-scrollbars", "--remote-debugging-pipe",
  `--user-data-dir=${opt.profile || "/tmp/vantage-browser-test"}`, `--window-size=${width},${height}`,
  "about:blank",
], { stdio: ["ignore", "ignore", "pipe", "pipe", "pipe"] });
let chromeLog = "";
chrome.stderr.on("data", (d) => { chromeLog += d; });
const killer = setTimeout(() => { console.log("FAIL timeout (120 s)"); finish(1); }, 120000);

// The pipe protocol: JSON messages terminated by a NUL byte; we write to fd 3, read fd 4.
const toChrome = chrome.stdio[3], fromChrome = chrome.stdio[4];
let nextId = 1, buffer = Buffer.alloc(0);
const waiting = new Map(), listeners = [];
fromChrome.on("data", (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  let end;
  while ((end = buffer.indexOf(0)) >= 0) {
    const msg = JSON.parse(buffer.subarray(0, end).toString("utf8"));
    buffer = buffer.subarray(end + 1);
    if (msg.id && waiting.has(msg.id)) {
      const { resolve, reject } = waiting.get(msg.id);
      waiting.delete(msg.id);
      msg.error ? reject(new Error(JSON.stringify(msg.error))) : resolve(msg.result);
    } else if (msg.method) {
      for (const l of listeners) l(msg);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  const msg = { id, method, params };
  if (sessionId) msg.sessionId = sessionId;
  toChrome.write(JSON.stringify(msg) + "\0");
  return new Promise((resolve, reject) => waiting.set(id, { resolve, reject }));
}

let failures = 0;
function check(name, ok, detail) {
  console.log(`${ok ? "ok  " : "FAIL"} ${name}${detail === undefined ? "" : ": " + detail}`);
  if (!ok) failures++;
}
function finish(code) {
  clearTimeout(killer);
  if (code && chromeLog) console.error(chromeLog.split("\n").slice(-20).join("\n"));
  // Wait for Chromium to exit, so that its profile directory can be removed after us.
  if (chrome.exitCode !== null || chrome.signalCode !== null) process.exit(code);
  chrome.on("exit", () => process.exit(code));
  setTimeout(() => process.exit(code), 5000);
  try { chrome.kill(); } catch (e) { process.exit(code); }
}

const consoleErrors = [];
async function main() {
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId: s } = await send("Target.attachToTarget", { targetId, flatten: true });
  const page = (method, params) => send(method, params, s);
  listeners.push((msg) => {
    if (msg.sessionId !== s) return;
    if (msg.method === "Runtime.exceptionThrown") {
      consoleErrors.push(msg.params.exceptionDetails.exception?.description || msg.params.exceptionDetails.text);
    } else if (msg.method === "Runtime.consoleAPICalled" && (msg.params.type === "error" || msg.params.type === "assert")) {
      consoleErrors.push(msg.params.args.map((a) => a.value ?? a.description).join(" "));
    } else if (msg.method === "Log.entryAdded" && msg.params.entry.level === "error") {
      consoleErrors.push(msg.params.entry.text);
    }
  });
  await page("Runtime.enable");
  await page("Log.enable");
  await page("Page.enable");
  await page("Emulation.setDeviceMetricsOverride", { width, height, deviceScaleFactor: 1, mobile: false });
  const evaluate = async (expression) => {
    const r = await page("Runtime.evaluate", { expression, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) throw new Error("page: " + (r.exceptionDetails.exception?.description || r.exceptionDetails.text));
    return r.result.value;
  };
  const frame = () => evaluate("new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(1))))");

  const t0 = Date.now();
  await page("Page.navigate", { url: "file://" + report + (opt.bench ? "#move=0&bench" : "") });
  for (let i = 0; ; i++) {
    const ready = await evaluate("document.body && document.body.dataset.ready === '1'").catch(() => false);
    if (ready) break;
    if (i > 1200) throw new Error("the page never got ready");
    await new Promise((r) => setTimeout(r, 50));
  }
  const loadMs = Date.now() - t0;
  const text = (id) => evaluate(`(document.getElementById(${JSON.stringify(id)}) || {}).textContent`);
  // A fingerprint of the map canvas, to see that a layer toggle changes the picture.
  const mapHash = () => evaluate(`(() => { const c = document.getElementById("map"), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let h = 0; for (let i = 0; i < d.length; i += 4) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2] + 17 * d[i + 3]) >>> 0; return h; })()`);

  // Move the slider as a person would: set its value and fire its input event.
  const seekMs = await evaluate(`(() => { const s = document.getElementById("slider"), t = performance.now();
    s.value = String(${Number(opt.move) | 0}); s.dispatchEvent(new Event("input", { bubbles: true }));
    return new Promise((r) => requestAnimationFrame(() => r(performance.now() - t))); })()`);
  await frame();
  const measured = { load_ms: loadMs, seek_ms: Number(seekMs.toFixed(1)) };
  const move = await text("move");
  check("#move", move === String(opt.move), `got ${move}, expected ${opt.move}`);
  if (opt.expect) {
    const area = await text("area"), obstacles = await text("obstacles");
    check("#area (coverage value)", area === opt.expect.area, `got ${area}, expected ${opt.expect.area}`);
    check("#obstacles", obstacles === opt.expect.obstacles, `got ${obstacles}, expected ${opt.expect.obstacles}`);
  }
  const rows = await evaluate(`Array.from(document.querySelectorAll("#cands-body tr.cand")).map((tr) => Array.from(tr.children).map((td) => td.textContent))`);
  if (opt.expect && opt.expect.score !== undefined) {
    check("candidate list shown", rows.length >= 1 && rows.length <= 12, `${rows.length} rows`);
    const best = rows.length ? parseFloat(rows[0][1]) : NaN;
    const want = opt.expect.score;
    // A planning strategy heads for the next stop of its tour, not always the best-scored view.
    if (!opt.expect.plan) {
      check("best candidate's score = the move's score (moves.csv)",
        Math.abs(best - want) <= 5e-4 * Math.max(1, Math.abs(want)), `got ${rows.length ? rows[0][1] : "none"}, expected ${want}`);
    }
    const chosen = await evaluate(`!!document.querySelector("#cands-body tr.chosen")`);
    check("chosen candidate highlighted", chosen);
  }
  if (opt.expect && opt.expect.plan) {
    // A planning strategy's move: the readout counts the legs and the tour of replay.json.
    const { legs, tour } = opt.expect.plan, shown = await text("plan");
    check("move has a plan (replay.json)", legs > 0, `${legs} legs, ${tour} after`);
    const want = `${legs} leg${legs === 1 ? "" : "s"} · ${tour} after`;
    check("#plan readout", shown === want, `got ${shown}, expected ${want}`);
  }
  const cells = await text("cells");
  check("seen-area cells counted", parseInt(cells, 10) > 0, cells);

  // Toggle every layer off and on again: the picture changes and comes back, no errors.
  for (const layer of ["area", "hist", "cands", "plan", "lines", "truth", "path", "features", "current", "wedges", "trail"]) {
    const id = "layer-" + layer;
    const exists = await evaluate(`!!document.getElementById("${id}")`);
    check(`layer ${layer} has a toggle`, exists);
    if (!exists) continue;
    const before = await mapHash();
    await evaluate(`document.getElementById("${id}").click()`); await frame();
    const toggled = await mapHash();
    await evaluate(`document.getElementById("${id}").click()`); await frame();
    const back = await mapHash();
    const mustChange = ["area", "hist", "cands", "lines", "truth", "path"];
    if (opt.expect && opt.expect.plan) mustChange.push("plan");
    if (mustChange.includes(layer)) {
      check(`layer ${layer} toggles the picture`, toggled !== before && back === before);
    } else {
      check(`layer ${layer} toggles back to the same picture`, back === before);
    }
  }
  // Play for a moment, then pause.
  await evaluate(`document.getElementById("play").click()`);
  await new Promise((r) => setTimeout(r, 300));
  await evaluate(`document.getElementById("play").click()`);
  await evaluate(`(() => { const s = document.getElementById("slider"); s.value = String(${Number(opt.move) | 0}); s.dispatchEvent(new Event("input")); })()`);
  await frame();
  if (opt.bench) {
    // Timings at load (before the background checkpoints) and again once they are built.
    for (const k of ["benchEndMs", "benchStepMs", "benchMeanMs", "benchMaxMs", "parseMs", "firstFrameMs"]) {
      measured[k] = Number(await evaluate(`document.body.dataset.${k}`));
    }
    for (let i = 0; i < 600 && !(await evaluate("document.body.dataset.checkpointsReady === '1'")); i++) {
      await new Promise((r) => setTimeout(r, 50));
    }
    measured.checkpointsMs = Number(await evaluate("document.body.dataset.checkpointsMs"));
    await evaluate(`(() => { const s = document.getElementById("slider"); s.value = "0"; s.dispatchEvent(new Event("input")); })()`);
    await frame();
    const after = await evaluate("window.vantageBench()");
    for (const [k, v] of Object.entries(after)) measured["afterCheckpoints_" + k] = Number(v.toFixed(1));
    // Seeking as a person does it, through the slider: to the end, then one step back.
    for (const [name, to] of [["sliderToEndMs", "slider.max"], ["sliderStepMs", "String(slider.max - 1)"]]) {
      measured[name] = Number((await evaluate(`(() => { const slider = document.getElementById("slider"), t = performance.now();
        slider.value = ${to}; slider.dispatchEvent(new Event("input"));
        return new Promise((r) => requestAnimationFrame(() => r(performance.now() - t))); })()`)).toFixed(1));
    }
  }
  const pageErrors = await text("errors");
  check("#errors", pageErrors === "errors: 0", pageErrors);
  check("no console errors", consoleErrors.length === 0, consoleErrors.join(" | "));
  if (opt.screenshot) {
    const { data } = await page("Page.captureScreenshot", { format: "png" });
    writeFileSync(opt.screenshot, Buffer.from(data, "base64"));
    console.log(`screenshot ${opt.screenshot}`);
  }
  console.log(JSON.stringify(measured));
}

main().then(() => finish(failures ? 1 : 0), (e) => { console.log("FAIL " + e.message); finish(1); });
