// Opens an HTML file in headless Chromium (playwright-core driving the system browser) and
// reports console errors, page errors, every request that is not the file itself or a data URI,
// and writes a full-page screenshot. Usage: node check.mjs REPORT.html SHOT.png [CHROMIUM]
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [file, shot, exe = "/usr/bin/chromium"] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), "tactile-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: exe,
  headless: true,
  args: [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
  viewport: { width: 1200, height: Number(process.env.VIEWPORT_H ?? 900) },
});
const page = context.pages()[0] ?? (await context.newPage());
const errors = [];
const requests = [];
const url = pathToFileURL(file).href;
page.on("console", (m) => { if (m.type() === "error" || m.type() === "warning") errors.push(`${m.type()}: ${m.text()}`); });
page.on("pageerror", (e) => errors.push(`pageerror: ${e.message}`));
page.on("requestfailed", (r) => { if (!r.url().startsWith("data:")) errors.push(`failed: ${r.url()}`); });
context.on("request", (r) => { const u = r.url(); if (u !== url && !u.startsWith("data:")) requests.push(u); });
await page.goto(url, { waitUntil: "load" });
await page.waitForTimeout(300);
const images = await page.evaluate(() => [...document.images].map((i) => ({ ok: i.complete && i.naturalWidth > 0, w: i.naturalWidth })));
const height = await page.evaluate(() => document.documentElement.scrollHeight);
await page.screenshot({ path: shot, fullPage: process.env.FULL_PAGE === "1" });
await context.close();
console.log(JSON.stringify({ errors, requests, images, height }));
