// The dashboard end to end, in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core): start `imitate serve` on a random loopback port over a fresh database,
// open the page, start a practice job from it (it asks for the write token), watch the
// learning curve gain points and the network version advance, check that the page talks to
// no host but the server, and that it says so when the server goes away. Screenshots go to
// target/browser-test/. Every wait is bounded; the whole test takes well under two minutes.
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, "../..");
const bin = process.env.IMITATE_BIN || join(root, "target/debug/imitate");
const out = join(root, "target/browser-test");
const TOKEN = "browser-test-token";
const deadline = Date.now() + 150_000;

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}

function startServer(dir) {
  writeFileSync(join(dir, "token"), TOKEN);
  const child = spawn(bin, ["serve", "--bind", "127.0.0.1:0", "--db", join(dir, "imitate.db"),
    "--token-file", join(dir, "token"), "--workers", "2"], { stdio: ["ignore", "ignore", "pipe"] });
  return new Promise((ok, ko) => {
    let buffer = "";
    const timer = setTimeout(() => ko(new Error("the server did not start")), 30_000);
    child.stderr.on("data", (chunk) => {
      buffer += chunk.toString();
      const m = /listening addr=(127\.0\.0\.1:\d+)/.exec(buffer);
      if (m) { clearTimeout(timer); ok({ child, base: `http://${m[1]}` }); }
    });
    child.on("exit", (code) => ko(new Error(`the server exited with ${code}: ${buffer}`)));
  });
}

async function waitFor(what, predicate, limitMs) {
  const until = Math.min(Date.now() + limitMs, deadline);
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() > until) fail(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 250));
  }
}

const dir = mkdtempSync(join(tmpdir(), "imitate-browser-"));
mkdirSync(out, { recursive: true });
const { child, base } = await startServer(dir);
let browser;
try {
  const created = await fetch(`${base}/v1/learners`, {
    method: "POST", headers: { "content-type": "application/json", authorization: `Bearer ${TOKEN}` },
    body: JSON.stringify({ name: "browser-robot", seed: 3 }),
  });
  if (created.status !== 201) fail(`creating a learner answered ${created.status}`);
  const learner = await created.json();

  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const foreign = [];
  page.on("request", (r) => { if (!r.url().startsWith(base + "/")) foreign.push(r.url()); });
  const consoleErrors = [];
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });

  await page.goto(`${base}/`);
  await waitFor("the learner to be listed", async () => (await page.textContent("[data-testid=learner-list]")).includes("browser-robot"), 15_000);
  await waitFor("the empty-learner explanation", () => page.isVisible("[data-testid=empty-learner]"), 15_000);
  await page.screenshot({ path: join(out, "dashboard-empty.png"), fullPage: true });

  // Without the token the server refuses; the page then asks for it.
  await page.fill("#practice-episodes", "2000");
  await page.click("[data-testid=start-practice]");
  await waitFor("the token field", () => page.isVisible("[data-testid=token]"), 10_000);
  await page.fill("[data-testid=token]", TOKEN);
  await page.click("[data-testid=start-practice]");
  await waitFor("the practice job to be queued", async () => /practice job #\d+ queued/.test(await page.textContent("[data-testid=practice-message]")), 10_000);

  const points = () => page.locator("[data-testid=chart-rewards] circle.point").count();
  // The job runs for a while: the curve must be seen growing, not only complete.
  const first = await waitFor("the first points of the learning curve", async () => { const n = await points(); return n >= 1 && n; }, 60_000);
  const later = await waitFor("more points", async () => { const n = await points(); return n > first && n; }, 60_000);
  if (first >= 2000) fail("the curve was complete at the first look: no growth seen");
  const version = await waitFor("the network version to advance", async () => {
    const v = Number(await page.textContent("[data-testid=network-version]"));
    return v >= 1 && v;
  }, 90_000);
  if (await page.isVisible("[data-testid=empty-learner]")) fail("the empty-learner explanation is still shown");
  // Rewards relative to each task's best lie on the report's axis; the raw ones do not.
  const yLabel = () => page.getAttribute("[data-testid=chart-rewards] svg", "aria-label");
  if (!(await yLabel()).startsWith("reward / task's best")) fail(`the reward chart is not relative: ${await yLabel()}`);
  const highest = async () => Math.max(...(await page.locator("[data-testid=chart-rewards] svg text[text-anchor=end]").allTextContents())
    .map(Number).filter((v) => Number.isFinite(v)));
  const relativeTop = await highest();
  await page.screenshot({ path: join(out, "dashboard.png"), fullPage: true });
  await page.check("[data-testid=raw-rewards]");
  await waitFor("the raw rewards", async () => (await yLabel()).startsWith("reward by"), 5_000);
  const rawTop = await highest();
  if (!(rawTop > relativeTop)) fail(`raw rewards (axis up to ${rawTop}) should exceed the relative ones (${relativeTop})`);
  await page.screenshot({ path: join(out, "dashboard-raw.png"), fullPage: true });
  await page.uncheck("[data-testid=raw-rewards]");
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(2500); // the next poll redraws the charts at the new width
  await page.screenshot({ path: join(out, "dashboard-phone.png"), fullPage: true });
  console.log(`learner #${learner.id}: ${first} → ${later} points on the learning curve, network version ${version}`);

  // A learner of another domain: the page names its domain, and its practice takes the
  // stored tasks of that domain (the built-in catalog is the household's).
  const post = async (path, body, expected) => {
    const r = await fetch(`${base}${path}`, {
      method: "POST", headers: { "content-type": "application/json", authorization: `Bearer ${TOKEN}` },
      body: JSON.stringify(body),
    });
    if (r.status !== expected) fail(`POST ${path} answered ${r.status}: ${await r.text()}`);
    return r.json();
  };
  const kitchen = await post("/v1/domains", JSON.parse(readFileSync(join(root, "domains/kitchen.json"), "utf8")), 201);
  for (const file of ["pick-cup.json", "place-held-cup-in-cabinet.json"]) {
    const task = JSON.parse(readFileSync(join(root, "domains/kitchen-tasks", file), "utf8"));
    await post("/v1/tasks", { task, domain: kitchen.id }, 201);
  }
  const cook = await post("/v1/learners", { name: "kitchen-robot", domain: kitchen.id }, 201);
  await page.setViewportSize({ width: 1280, height: 900 });
  await waitFor("the kitchen learner to be listed with its domain", async () =>
    (await page.textContent("[data-testid=learner-list]")).includes(`kitchen-robot (#${cook.id}) · kitchen`), 15_000);
  await page.click("text=kitchen-robot");
  await waitFor("the kitchen learner's domain", async () =>
    (await page.textContent("[data-testid=domain]")) === `kitchen (#${kitchen.id})`, 15_000);
  await page.fill("#practice-episodes", "20");
  await page.click("[data-testid=start-practice]");
  await waitFor("the kitchen practice job to be queued", async () =>
    /practice job #\d+ queued \(20 episodes\)/.test(await page.textContent("[data-testid=practice-message]")), 10_000);
  const practice = (await (await fetch(`${base}/v1/jobs?learner_id=${cook.id}`)).json()).filter((j) => j.kind === "practice");
  if (practice.length !== 1 || practice[0].payload.task_ids.length !== 2) fail(`the kitchen practice: ${JSON.stringify(practice)}`);
  await page.screenshot({ path: join(out, "dashboard-kitchen.png"), fullPage: true });

  // The server goes away: the page says so.
  child.kill("SIGKILL");
  await waitFor("the page to notice the server is gone", async () =>
    (await page.getAttribute("[data-testid=connection]", "class")).includes("down"), 15_000);
  await page.screenshot({ path: join(out, "dashboard-offline.png") });

  if (foreign.length > 0) fail(`the page requested other hosts: ${foreign.join(", ")}`);
  const unexpected = consoleErrors.filter((e) => !/Failed to load resource|ERR_CONNECTION_REFUSED/.test(e));
  if (unexpected.length > 0) fail(`console errors: ${unexpected.join(" | ")}`);
  console.log(`ok: screenshots in ${out}`);
} finally {
  if (browser) await browser.close();
  child.kill("SIGKILL");
  rmSync(dir, { recursive: true, force: true });
}
