// The run report: everything drawn from window.CROSSBENCH_REPORT (report_data.js), written by
// `crossbench run` beside this file. Classic script: the page opens from file://.
(function () {
  "use strict";
  var R = window.CROSSBENCH_REPORT;
  var status = document.getElementById("status");
  var problems = [];
  window.addEventListener("error", function (e) { problems.push(String(e.message)); });
  if (!R) {
    status.textContent = "report_data.js is missing: nothing to show";
    return;
  }
  var S = R.summary || {};

  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(v, digits) {
    if (v === null || v === undefined) return "–";
    if (typeof v !== "number") return String(v);
    return v.toFixed(digits === undefined ? 2 : digits);
  }

  // ---- Header and verdicts ----
  document.title = "crossbench: " + (S.scenario || "run") + " " + (S.result || "");
  document.getElementById("title").textContent = S.scenario || "crossbench run";
  var badge = document.getElementById("badge");
  badge.textContent = (S.result || "?") + (S.reason ? ": " + S.reason : "") + (R.partial ? " (partial)" : "");
  badge.className = "badge " + (S.result || "error");
  document.getElementById("facts").textContent =
    fmt(S.sim_time_s, 1) + " s simulated in " + fmt(S.wall_time_s, 2) + " s (" +
    fmt(S.real_time_factor, 0) + "x real time) · seed " + S.seed + " · " + (S.autonomy || "") +
    (S.provenance ? " · crossbench " + S.provenance.version + " " + S.provenance.commit : "");

  var expTable = document.getElementById("expectations");
  ((S.expect || {}).checks || []).forEach(function (c) {
    var tr = el("tr");
    tr.appendChild(el("td", {}, c.name));
    tr.appendChild(el("td", {}, c.expected));
    tr.appendChild(el("td", {}, c.actual));
    tr.appendChild(el("td", { "class": c.passed ? "pass" : "miss" }, c.passed ? "met" : "MISSED"));
    expTable.appendChild(tr);
  });

  var metrics = document.getElementById("metrics");
  function metric(name, value, unit) {
    if (value === undefined || value === null) return;
    var tr = el("tr");
    tr.appendChild(el("th", {}, name));
    tr.appendChild(el("td", {}, (typeof value === "number" ? fmt(value) : value) + (unit ? " " + unit : "")));
    metrics.appendChild(tr);
  }
  var path = S.path || {};
  metric("driven", path.driven_m, "m");
  metric("optimal on the true map", path.optimal_on_true_map_m, "m");
  metric("path ratio", path.ratio);
  metric("min clearance", (S.metrics || {}).min_clearance_m, "m");
  var loc = S.localization;
  if (loc) {
    metric("ATE rmse (" + loc.estimate + ")", loc.ate_m.rmse, "m");
    metric("RPE per metre", fmt(loc.rpe_per_m.translation_m.rmse, 3) + " m, " + fmt(loc.rpe_per_m.rotation_deg.rmse) + " deg");
  }
  var slam = S.slam;
  if (slam) {
    if (slam.smoothed) metric("ATE rmse (SLAM, smoothed by the pose graph)", slam.smoothed.ate_m.rmse, "m");
    metric("SLAM scans registered", slam.registered + " of " + slam.scans + ", " + slam.loop_edges + " loop edges");
    // What a scan's surfels fix of its pose without the odometry's prior (summary.json's
    // slam.scan_fix): where it is much looser than the prior, the prior carries the pose.
    var fix = slam.scan_fix;
    if (fix && fix.registrations)
      metric("a scan fixes by itself (median)", fmt(fix.weakest_horizontal_sigma_m.median, 3) + " m, " + fmt(fix.heading_sigma_deg.median) + " deg");
  }
  var maps = S.maps;
  if (maps) {
    metric("elevation rmse", maps.elevation_rmse_m, "m");
    metric("crossability agreement", maps.crossability_agreement, "");
    metric("known area", maps.known_area_m2, "m²");
  }
  if (S.planning) metric("plans (mean time)", S.planning.plans + " (" + fmt(S.planning.mean_plan_ms, 1) + " ms)");
  if (S.compute_ms_per_sim_s) {
    var c = S.compute_ms_per_sim_s, parts = [];
    for (var k in c) parts.push(k + " " + fmt(c[k], 1));
    metric("compute, ms per simulated s", parts.join(" · "));
  }
  if (S.gave_up) metric("gave up", S.gave_up);

  // ---- Maps with the paths over them ----
  var T = R.trajectory || { t: [], gt: [], est: [], cost: [] };
  // With SLAM the estimate is the SLAM's, and the odometry is drawn beside it.
  if (T.odometry) {
    document.getElementById("estimate-name").textContent = "estimated path (SLAM)";
    document.getElementById("odometry-legend").hidden = false;
    document.getElementById("odometry-legend-3d").hidden = false;
  }
  var mapsDiv = document.getElementById("maps");
  var extent = R.maps && R.maps.extent;
  var captions = { occupancy: "occupancy (free, occupied, occluded, unknown)",
                   elevation: "elevation, hill-shaded (dim: occluded, estimated)",
                   crossability: "crossability (green all headings, yellow some, red none)",
                   cost: "cost map as the navigator plans (dark red lethal)" };
  function drawPolyline(ctx, pts, toPx, colour, width, outline) {
    if (!pts || pts.length < 2) return;
    ctx.lineJoin = "round";
    var passes = outline ? [[outline, width + 2], [colour, width]] : [[colour, width]];
    passes.forEach(function (p) {
      ctx.strokeStyle = p[0];
      ctx.lineWidth = p[1];
      ctx.beginPath();
      pts.forEach(function (q, i) {
        var a = toPx(q[0], q[1]);
        if (i === 0) ctx.moveTo(a[0], a[1]); else ctx.lineTo(a[0], a[1]);
      });
      ctx.stroke();
    });
  }
  function drawMap(name, file) {
    var fig = el("figure");
    var canvas = el("canvas", { "class": "map" });
    fig.appendChild(canvas);
    fig.appendChild(el("figcaption", {}, captions[name] || name));
    mapsDiv.appendChild(fig);
    var img = new Image();
    img.onload = function () {
      var scale = Math.max(1, Math.floor(900 / Math.max(img.width, img.height)));
      canvas.width = img.width * scale;
      canvas.height = img.height * scale;
      var ctx = canvas.getContext("2d");
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
      var sx = canvas.width / (extent.x[1] - extent.x[0]), sy = canvas.height / (extent.y[1] - extent.y[0]);
      var toPx = function (x, y) { return [(x - extent.x[0]) * sx, (extent.y[1] - y) * sy]; };
      var w = Math.max(1.5, canvas.width / 500);
      (R.plans || []).forEach(function (p, i, all) {
        if (i < all.length - 1) drawPolyline(ctx, p.path, toPx, "rgba(31,211,230,0.35)", w * 0.7);
      });
      if (R.plans && R.plans.length) drawPolyline(ctx, R.plans[R.plans.length - 1].path, toPx, "#1fd3e6", w);
      drawPolyline(ctx, T.gt, toPx, "#ffffff", w, "rgba(0,0,0,0.7)");
      if (T.odometry) drawPolyline(ctx, T.odometry, toPx, "#ffd400", w * 0.7);
      drawPolyline(ctx, T.est, toPx, "#e6301e", w);
      (R.waypoints || []).forEach(function (q, i, all) {
        var a = toPx(q[0], q[1]);
        ctx.fillStyle = "#000";
        ctx.beginPath(); ctx.arc(a[0], a[1], 4 * w, 0, 2 * Math.PI); ctx.fill();
        ctx.fillStyle = i === all.length - 1 ? "#ff00ff" : "#ff9600";
        ctx.beginPath(); ctx.arc(a[0], a[1], 3 * w, 0, 2 * Math.PI); ctx.fill();
      });
    };
    img.onerror = function () { fig.appendChild(el("figcaption", {}, file + " is missing")); };
    img.src = file;
  }
  if (extent && R.maps.images) {
    ["occupancy", "elevation", "crossability", "cost"].forEach(function (name) {
      if (R.maps.images[name]) drawMap(name, R.maps.images[name]);
    });
  } else {
    mapsDiv.appendChild(el("p", {}, "This run built no maps (no scanner, or it ended before the first scan)."));
  }

  // ---- Plots over time ----
  var plots = document.getElementById("plots");
  // Figures are laid out first and drawn after, when their canvases have their final size.
  var drawings = [];
  function sizedContext(canvas) {
    var dpr = window.devicePixelRatio || 1;
    canvas.width = canvas.clientWidth * dpr;
    canvas.height = canvas.clientHeight * dpr;
    var ctx = canvas.getContext("2d");
    ctx.scale(dpr, dpr);
    return ctx;
  }
  function plot(title, unit, series, options) {
    options = options || {};
    var fig = el("figure");
    var canvas = el("canvas", { "class": "plot" });
    fig.appendChild(canvas);
    var legend = el("figcaption");
    legend.textContent = title + (unit ? " [" + unit + "]" : "") + " against time [s]" +
      (series.length > 1 ? ": " + series.map(function (s) { return s.name; }).join(", ") : "");
    fig.appendChild(legend);
    plots.appendChild(fig);
    drawings.push(function () { drawPlot(canvas, series, options); });
  }
  function drawPlot(canvas, series, options) {
    var ctx = sizedContext(canvas);
    var W = canvas.clientWidth, H = canvas.clientHeight, L = 48, B = 22, Tp = 8, Rp = 8;
    var t1 = Math.max(S.sim_time_s || 0, T.t.length ? T.t[T.t.length - 1] : 1, 1e-3);
    var lo = options.min !== undefined ? options.min : Infinity, hi = -Infinity;
    series.forEach(function (s) { s.y.forEach(function (v) { if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }); });
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) hi = lo + 1;
    hi += 0.05 * (hi - lo);
    var X = function (t) { return L + (W - L - Rp) * t / t1; };
    var Y = function (v) { return Tp + (H - Tp - B) * (1 - (v - lo) / (hi - lo)); };
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#5b6375";
    ctx.strokeStyle = "#e3e1da";
    for (var i = 0; i <= 4; ++i) {
      var v = lo + (hi - lo) * i / 4, y = Y(v);
      ctx.beginPath(); ctx.moveTo(L, y); ctx.lineTo(W - Rp, y); ctx.stroke();
      ctx.fillText(v.toPrecision(3), 2, y + 4);
    }
    for (i = 0; i <= 5; ++i) {
      var t = t1 * i / 5;
      ctx.fillText(t.toFixed(0), X(t) - 6, H - 6);
    }
    (options.bands || []).forEach(function (b) {
      ctx.fillStyle = b.colour;
      ctx.fillRect(X(b.from), Tp, Math.max(1, X(b.to) - X(b.from)), H - Tp - B);
    });
    series.forEach(function (s) {
      ctx.strokeStyle = s.colour;
      ctx.lineWidth = 1.6;
      ctx.beginPath();
      var started = false;
      s.y.forEach(function (v, k) {
        if (!isFinite(v)) { started = false; return; }
        if (!started) { ctx.moveTo(X(s.t[k]), Y(v)); started = true; } else ctx.lineTo(X(s.t[k]), Y(v));
      });
      ctx.stroke();
    });
    (options.marks || []).forEach(function (m) {
      ctx.strokeStyle = m.colour; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(X(m.t), Tp); ctx.lineTo(X(m.t), H - B); ctx.stroke();
    });
  }
  var faultBands = [];
  (S.faults || []).forEach(function (f) {
    (f.episodes || []).forEach(function (e) {
      faultBands.push({ from: e.begin_s, to: e.end_s === null ? (S.sim_time_s || 0) : e.end_s, colour: "rgba(192,57,43,0.12)" });
    });
  });
  if (T.t.length) {
    plot("speed", "m/s", [{ name: "true", t: T.t, y: T.speed, colour: "#1d2330" },
                          { name: "commanded", t: T.t, y: T.command, colour: "#2e86c1" }],
         { min: 0, bands: faultBands });
    var errorOf = function (path) {
      return T.gt.map(function (g, k) { var e = path[k]; return Math.hypot(e[0] - g[0], e[1] - g[1], e[2] - g[2]); });
    };
    var errors = [{ name: T.odometry ? "position (SLAM)" : "position", t: T.t, y: errorOf(T.est), colour: "#e6301e" }];
    if (T.odometry) errors.push({ name: "position (odometry)", t: T.t, y: errorOf(T.odometry), colour: "#d4ac0d" });
    plot("localization error, estimate minus truth", "m", errors, { min: 0 });
    if (T.cost && T.cost.length) {
      plot("cost under the robot (final cost map; lethal and unknown left out)", "", [{ name: "cost", t: T.t,
        y: T.cost.map(function (v) { return v === null ? NaN : v; }), colour: "#b9770e" }], { min: 0 });
    }
  }
  // Fault timeline: one row per fault (its episodes as bars, its detection as a tick) and the
  // health monitor's verdicts along the bottom.
  (function () {
    var faults = S.faults || [], health = S.sensor_health || [];
    var fig = el("figure");
    var canvas = el("canvas", { "class": "plot" });
    fig.appendChild(canvas);
    fig.appendChild(el("figcaption", {}, faults.length
      ? "fault timeline: red bars scheduled faults, black ticks their detection; bottom row the health monitor (green ok, amber degraded, red failed)"
      : "fault timeline: no faults scheduled in this run"));
    plots.appendChild(fig);
    drawings.push(function () { drawTimeline(canvas, faults, health); });
  })();
  function drawTimeline(canvas, faults, health) {
    var ctx = sizedContext(canvas);
    var W = canvas.clientWidth, H = canvas.clientHeight, L = 110, Rp = 8;
    var t1 = Math.max(S.sim_time_s || 1, 1e-3);
    var X = function (t) { return L + (W - L - Rp) * t / t1; };
    var rows = faults.length + 1, rowH = Math.min(26, (H - 24) / rows);
    ctx.font = "11px system-ui, sans-serif";
    faults.forEach(function (f, i) {
      var y = 6 + i * rowH;
      ctx.fillStyle = "#5b6375";
      ctx.fillText(f.type + (f.sensor && f.sensor !== "all" ? " " + f.sensor : ""), 2, y + rowH * 0.6);
      (f.episodes || []).forEach(function (e) {
        var end = e.end_s === null ? t1 : e.end_s;
        ctx.fillStyle = "rgba(192,57,43," + (0.35 + 0.5 * (f.severity || 1)) + ")";
        ctx.fillRect(X(e.begin_s), y + 3, Math.max(2, X(end) - X(e.begin_s)), rowH - 6);
      });
      if (f.detected_s !== null && f.detected_s !== undefined) {
        ctx.fillStyle = "#000";
        ctx.fillRect(X(f.detected_s) - 1, y, 3, rowH);
      }
    });
    var y = 6 + faults.length * rowH;
    ctx.fillStyle = "#5b6375";
    ctx.fillText("health", 2, y + rowH * 0.6);
    var colours = { ok: "#2f8f4e", degraded: "#e0a526", failed: "#c0392b" };
    var state = "ok", from = 0;
    health.concat([{ time_s: t1, state: null }]).forEach(function (e) {
      ctx.fillStyle = colours[state] || "#999";
      ctx.fillRect(X(from), y + 3, Math.max(1, X(e.time_s) - X(from)), rowH - 6);
      state = e.state; from = e.time_s;
    });
    ctx.fillStyle = "#5b6375";
    for (var i = 0; i <= 5; ++i) ctx.fillText((t1 * i / 5).toFixed(0), X(t1 * i / 5) - 6, H - 6);
  }
  drawings.forEach(function (draw) { draw(); });

  // ---- 3D view ----
  var view = document.getElementById("view3d");
  var hash = {};
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
    var p = kv.split("=");
    if (p[0]) hash[p[0]] = p.length > 1 ? decodeURIComponent(p[1]) : "1";
  });
  if (hash.only3d) document.body.classList.add("only3d");
  window.crossbenchView = null;
  function note(text) { view.appendChild(el("div", { "class": "note" }, text)); }
  if (typeof THREE === "undefined") {
    note("three.js was not found when this report was written (Debian package libjs-three): no 3D view");
  } else if (R.terrain) {
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      renderer = null;
      note("WebGL is not available in this browser: no 3D view");
    }
    if (renderer) {
      renderer.setPixelRatio(window.devicePixelRatio || 1);
      renderer.setSize(view.clientWidth, view.clientHeight);
      renderer.setClearColor(0x202830);
      view.appendChild(renderer.domElement);
      var scene = new THREE.Scene();
      var vertexColors = THREE.VertexColors !== undefined ? THREE.VertexColors : true;
      var layers = { paths: new THREE.Group() };
      scene.add(layers.paths);

      // Terrain: the world's true heights, coloured by height.
      var G = R.terrain, nx = G.nx, ny = G.ny;
      var pos = new Float32Array(nx * ny * 3), col = new Float32Array(nx * ny * 3);
      var zlo = Infinity, zhi = -Infinity;
      G.z.forEach(function (z) { zlo = Math.min(zlo, z); zhi = Math.max(zhi, z); });
      var span = Math.max(zhi - zlo, 0.5);
      for (var j = 0; j < ny; ++j) {
        for (var i = 0; i < nx; ++i) {
          var k = j * nx + i, z = G.z[k], u = (z - zlo) / span;
          pos[3 * k] = G.x0 + i * G.step; pos[3 * k + 1] = G.y0 + j * G.step; pos[3 * k + 2] = z;
          col[3 * k] = 0.55 + 0.35 * u; col[3 * k + 1] = 0.5 + 0.3 * u; col[3 * k + 2] = 0.35 + 0.25 * u;
        }
      }
      var index = [];
      for (j = 0; j + 1 < ny; ++j) {
        for (i = 0; i + 1 < nx; ++i) {
          var a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
          index.push(a, b, d, a, d, c);
        }
      }
      var geometry = new THREE.BufferGeometry();
      geometry.setAttribute("position", new THREE.BufferAttribute(pos, 3));
      geometry.setAttribute("color", new THREE.BufferAttribute(col, 3));
      geometry.setIndex(index);
      geometry.computeVertexNormals();
      layers.terrain = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: vertexColors, side: THREE.DoubleSide }));
      scene.add(layers.terrain);
      scene.add(new THREE.AmbientLight(0xffffff, 0.45));
      var sun = new THREE.DirectionalLight(0xffffff, 0.75);
      sun.position.set(-1, 1, 1.4);
      scene.add(sun);

      // The point-cloud map, lifted 2 cm so it shows over the terrain it lies on.
      if (R.cloud && R.cloud.length) {
        var n = R.cloud.length / 3, cp = new Float32Array(R.cloud.length), cc = new Float32Array(R.cloud.length);
        for (k = 0; k < n; ++k) {
          cp[3 * k] = R.cloud[3 * k]; cp[3 * k + 1] = R.cloud[3 * k + 1]; cp[3 * k + 2] = R.cloud[3 * k + 2] + 0.02;
          var h = Math.min(1, Math.max(0, (R.cloud[3 * k + 2] - zlo) / span));
          cc[3 * k] = 0.2 + 0.8 * h; cc[3 * k + 1] = 0.9; cc[3 * k + 2] = 1.0 - 0.5 * h;
        }
        var cloud = new THREE.BufferGeometry();
        cloud.setAttribute("position", new THREE.BufferAttribute(cp, 3));
        cloud.setAttribute("color", new THREE.BufferAttribute(cc, 3));
        layers.cloud = new THREE.Points(cloud, new THREE.PointsMaterial({ size: 0.12, vertexColors: vertexColors }));
        scene.add(layers.cloud);
      }
      // The objects, flat-shaded in a colour per material.
      if (R.objects && R.objects.faces.length) {
        var O = R.objects, palette = [0x9e9994, 0xd95a33, 0x4d73cc, 0xbfa64d, 0x804d99, 0x4da699, 0xcc8099, 0x738c4d];
        var og = new THREE.BufferGeometry();
        var ov = new Float32Array(O.vertices), oc = new Float32Array(O.vertices.length);
        for (k = 0; k < O.materials.length; ++k) {
          var colour = new THREE.Color(palette[O.materials[k] % palette.length]);
          for (var v = 0; v < 3; ++v) {
            var at = 3 * (3 * k + v);
            oc[at] = colour.r; oc[at + 1] = colour.g; oc[at + 2] = colour.b;
          }
        }
        og.setAttribute("position", new THREE.BufferAttribute(ov, 3));
        og.setAttribute("color", new THREE.BufferAttribute(oc, 3));
        og.computeVertexNormals();
        layers.objects = new THREE.Mesh(og, new THREE.MeshLambertMaterial({ vertexColors: vertexColors, side: THREE.DoubleSide }));
        scene.add(layers.objects);
      }
      function line(points, colour, lift) {
        if (!points || points.length < 2) return;
        var p = new Float32Array(points.length * 3);
        points.forEach(function (q, k) {
          p[3 * k] = q[0]; p[3 * k + 1] = q[1]; p[3 * k + 2] = (q.length > 2 ? q[2] : groundAt(q[0], q[1])) + lift;
        });
        var g = new THREE.BufferGeometry();
        g.setAttribute("position", new THREE.BufferAttribute(p, 3));
        layers.paths.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour })));
      }
      function groundAt(x, y) {
        var i = Math.round((x - G.x0) / G.step), j = Math.round((y - G.y0) / G.step);
        i = Math.max(0, Math.min(nx - 1, i)); j = Math.max(0, Math.min(ny - 1, j));
        return G.z[j * nx + i];
      }
      line(T.gt, 0xffffff, 0.05);
      if (T.odometry) line(T.odometry, 0xffd400, 0.04);
      line(T.est, 0xe6301e, 0.05);
      if (R.plans && R.plans.length) line(R.plans[R.plans.length - 1].path, 0x1fd3e6, 0.08);

      // Camera: z up, looking at the driven path's middle from the south-west, unless the
      // address says otherwise (#camera=x,y,z&target=x,y,z).
      var mid = T.gt.length ? T.gt[Math.floor(T.gt.length / 2)] : [G.x0 + 0.5 * (nx - 1) * G.step, G.y0 + 0.5 * (ny - 1) * G.step, 0];
      var reach = Math.max(10, 0.6 * (nx - 1) * G.step);
      var camera = new THREE.PerspectiveCamera(50, view.clientWidth / view.clientHeight, 0.05, 2000);
      camera.up.set(0, 0, 1);
      var target = new THREE.Vector3(mid[0], mid[1], groundAt(mid[0], mid[1]));
      camera.position.set(target.x - 0.6 * reach, target.y - 0.9 * reach, target.z + 0.8 * reach);
      function vec(text) { var v = text.split(",").map(Number); return v.length === 3 && v.every(isFinite) ? new THREE.Vector3(v[0], v[1], v[2]) : null; }
      if (hash.target && vec(hash.target)) target.copy(vec(hash.target));
      if (hash.camera && vec(hash.camera)) camera.position.copy(vec(hash.camera));
      camera.lookAt(target);
      var controls = null;
      if (THREE.OrbitControls) {
        controls = new THREE.OrbitControls(camera, renderer.domElement);
        controls.target.copy(target);
        controls.update();
      } else {
        note("OrbitControls.js is missing: the view is fixed");
      }
      function render() { renderer.render(scene, camera); }
      if (controls) controls.addEventListener("change", render);
      window.addEventListener("resize", function () {
        camera.aspect = view.clientWidth / view.clientHeight;
        camera.updateProjectionMatrix();
        renderer.setSize(view.clientWidth, view.clientHeight);
        render();
      });
      render();
      // For tests and users' scripts: the projection of a world point to view pixels.
      window.crossbenchView = {
        webgl: !!renderer.getContext(),
        project: function (x, y, z) {
          var v = new THREE.Vector3(x, y, z).project(camera);
          return [(v.x + 1) / 2 * view.clientWidth, (1 - v.y) / 2 * view.clientHeight];
        },
        terrainHeight: groundAt,
        // Layers "terrain", "objects", "cloud" and "paths" on or off.
        setVisible: function (name, on) { if (layers[name]) { layers[name].visible = on; render(); } },
        render: render
      };
    }
  }
  status.textContent = problems.length ? "errors: " + problems.join("; ") : "ready";
  document.body.setAttribute("data-ready", "1");
})();
