// Browser test of the run report: a real run's report.html opened from file:// in Debian's
// Chromium (WebGL through SwiftShader), driven by playwright-core.
//   node report_test.js CROSSBENCH_BINARY SCENARIO OUT_DIR
// Checks: no console errors, which path is drawn as the estimate, a WebGL context, the terrain
// shows where it projects, and the picture changes when the camera is dragged. Screenshots are
// kept in OUT_DIR.
"use strict";
const { execFileSync } = require("child_process");
const fs = require("fs");
const path = require("path");
const { chromium } = require("playwright-core");

const [binary, scenario, out] = process.argv.slice(2);
if (!binary || !scenario || !out) {
  console.error("usage: node report_test.js CROSSBENCH_BINARY SCENARIO OUT_DIR");
  process.exit(2);
}
const failures = [];
function check(ok, what) {
  console.log((ok ? "ok    " : "FAIL  ") + what);
  if (!ok) failures.push(what);
}

(async () => {
  fs.rmSync(out, { recursive: true, force: true });
  const run = path.join(out, "run");
  execFileSync(binary, ["run", scenario, "--out", run, "--quiet"], { stdio: "inherit" });
  const page_url = "file://" + path.resolve(run, "report.html");

  const browser = await chromium.launch({
    executablePath: "/usr/bin/chromium",
    args: ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--ignore-gpu-blocklist"],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
    page.on("pageerror", (e) => errors.push("page error: " + e.message));
    page.on("requestfailed", (r) => errors.push("failed to load " + r.url()));

    // The whole page first, for the record.
    await page.goto(page_url);
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    await page.waitForTimeout(500);  // the map images draw when they have loaded
    await page.screenshot({ path: path.join(out, "report_page.png"), fullPage: true });
    check(await page.$$eval("#expectations tr", (rows) => rows.length) > 1, "the verdicts table has rows");
    check(await page.$$eval("#maps canvas", (c) => c.length) === 4, "four maps are drawn");
    // The path drawn as the estimate is the pose the autonomy drove on: with SLAM the SLAM's,
    // named so, with the odometry beside it in its own legend entry and error curve.
    const paths = await page.evaluate(() => {
      const R = window.CROSSBENCH_REPORT, T = R.trajectory;
      const plotted = Array.from(document.querySelectorAll("figcaption")).map((c) => c.textContent).join(" | ");
      return { slam: !!R.summary.slam, name: document.getElementById("estimate-name").textContent,
               odometry_shown: !document.getElementById("odometry-legend").hidden,
               odometry: T.odometry ? T.odometry.length : 0, est: T.est.length, plotted };
    });
    if (paths.slam) {
      check(paths.name === "estimated path (SLAM)" && paths.odometry_shown && paths.odometry === paths.est,
            `the SLAM's path is drawn as the estimate, the odometry beside it (${paths.odometry} of ${paths.est} samples)`);
      check(paths.plotted.includes("position (odometry)"), "the localization error is plotted for the odometry too");
    } else {
      check(paths.name === "estimated path (odometry)" && !paths.odometry_shown && paths.odometry === 0,
            "the odometry's path is drawn as the estimate");
    }

    // Then the 3D view alone, filling the window.
    await page.goto(page_url + "#only3d");
    await page.reload();
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    const webgl = await page.evaluate(() => {
      const v = window.crossbenchView;
      const canvas = document.querySelector("#view3d canvas");
      const gl = canvas && (canvas.getContext("webgl2") || canvas.getContext("webgl"));
      return { view: !!(v && v.webgl), context: !!gl };
    });
    check(webgl.view && webgl.context, "a WebGL context exists");

    // Pixels of the rendered view (the drawing buffer is preserved), compared with the
    // background colour 0x202830, at points where the test knows the terrain projects: a grid
    // over the terrain, projected by the page's own camera.
    const sample = () => page.evaluate(() => {
      const R = window.CROSSBENCH_REPORT, v = window.crossbenchView;
      const gl_canvas = document.querySelector("#view3d canvas");
      const c = document.createElement("canvas");
      c.width = gl_canvas.width; c.height = gl_canvas.height;
      const ctx = c.getContext("2d");
      ctx.drawImage(gl_canvas, 0, 0);
      const px = ctx.getImageData(0, 0, c.width, c.height).data;
      const scale = gl_canvas.width / gl_canvas.clientWidth;
      const at = (x, y) => {
        const i = (Math.floor(y * scale) * c.width + Math.floor(x * scale)) * 4;
        return [px[i], px[i + 1], px[i + 2]];
      };
      const G = R.terrain, background = [32, 40, 48];
      let inside = 0, differs = 0;
      for (let a = 0.1; a < 0.95; a += 0.1) {
        for (let b = 0.1; b < 0.95; b += 0.1) {
          const x = G.x0 + a * (G.nx - 1) * G.step, y = G.y0 + b * (G.ny - 1) * G.step;
          const p = v.project(x, y, v.terrainHeight(x, y));
          if (p[0] < 2 || p[1] < 2 || p[0] > gl_canvas.clientWidth - 2 || p[1] > gl_canvas.clientHeight - 2) continue;
          ++inside;
          const q = at(p[0], p[1]);
          if (Math.abs(q[0] - background[0]) + Math.abs(q[1] - background[1]) + Math.abs(q[2] - background[2]) > 30) ++differs;
        }
      }
      let hash = 0;
      for (let i = 0; i < px.length; i += 4 * 97) hash = (hash * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) >>> 0;
      const samples = [];
      for (let i = 0; i < px.length; i += 4 * 101) samples.push(px[i] + px[i + 1] + px[i + 2]);
      return { inside, differs, hash, samples };
    });
    // The terrain alone: the point cloud and the paths would cover it.
    await page.evaluate(() => ["cloud", "paths", "objects"].forEach((l) => window.crossbenchView.setVisible(l, false)));
    const terrain = await sample();
    check(terrain.inside >= 20, `terrain points project into the view (${terrain.inside} of 81)`);
    check(terrain.differs >= 0.9 * terrain.inside,
          `the terrain shows where it projects (${terrain.differs} of ${terrain.inside} points differ from the background)`);
    await page.screenshot({ path: path.join(out, "report_3d_terrain.png") });
    await page.evaluate(() => { window.crossbenchView.setVisible("terrain", false); });
    const none = await sample();
    check(none.differs === 0, `with the terrain hidden those points show the background (${none.differs} differ)`);
    await page.evaluate(() => ["terrain", "objects", "cloud", "paths"].forEach((l) => window.crossbenchView.setVisible(l, true)));

    const before = await sample();
    await page.screenshot({ path: path.join(out, "report_3d.png") });

    // Drag to orbit the camera.
    const box = await (await page.$("#view3d canvas")).boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    for (let k = 1; k <= 10; ++k) await page.mouse.move(box.x + box.width / 2 + 25 * k, box.y + box.height / 2 + 6 * k);
    await page.mouse.up();
    await page.waitForTimeout(200);
    const after = await sample();
    let changed = 0;
    for (let i = 0; i < before.samples.length; ++i) if (Math.abs(before.samples[i] - after.samples[i]) > 30) ++changed;
    check(changed > 0.05 * before.samples.length,
          `the picture changes when the camera moves (${changed} of ${before.samples.length} sampled pixels)`);
    await page.screenshot({ path: path.join(out, "report_3d_moved.png") });

    check(errors.length === 0, "no console errors" + (errors.length ? ": " + errors.join(" | ") : ""));
  } finally {
    await browser.close();
  }
  if (failures.length) {
    console.error(`${failures.length} check(s) failed; screenshots in ${out}`);
    process.exit(1);
  }
  console.log(`all checks passed; screenshots in ${out}`);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
