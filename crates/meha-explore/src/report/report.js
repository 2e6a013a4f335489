// The report page: draws the figures of the embedded JSON with plotly.js, fills the
// details of a front design on click (plot or table: variables, traces, Bode plot), sorts
// the front table. No network.
(function () {
  "use strict";
  const R = JSON.parse(document.getElementById("meha-data").textContent);
  const config = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ["sendDataToCloud"] };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  // As the tables written in Rust (units::cell with report::TABLE_DIGITS = 5): 5 significant
  // digits, thousands not grouped, e-notation outside 1e-4 … 1e9.
  const fmt = (v) => {
    if (v === null || v === undefined) return "–";
    if (typeof v !== "number") return esc(v);
    if (v !== 0 && (Math.abs(v) < 1e-4 || Math.abs(v) >= 1e9)) return v.toExponential(4);
    return v.toLocaleString("en-US", { maximumSignificantDigits: 5, useGrouping: false });
  };

  function table(head, rows) {
    let h = "<table class='kv'><thead><tr>" + head.map((x) => "<th>" + esc(x) + "</th>").join("") + "</tr></thead><tbody>";
    for (const r of rows) h += "<tr>" + r.map((x, i) => "<td" + (i ? " class='num'" : "") + ">" + fmt(x) + "</td>").join("") + "</tr>";
    return h + "</tbody></table>";
  }

  function tracePlot(d) {
    const data = [];
    const colors = ["#1f77b4", "#2ca02c", "#9467bd"];
    d.traces.forEach((t, m) => {
      if (t.error) return;
      const c = colors[m % colors.length];
      if (m === 0) data.push({ x: t.t, y: t.cmd, name: "command", line: { color: "black", dash: "dash", width: 1.5 }, xaxis: "x", yaxis: "y" });
      data.push({ x: t.t, y: t.defl, name: "deflection (" + t.mode + ")", line: { color: c }, xaxis: "x", yaxis: "y", legendgroup: t.mode });
      data.push({ x: t.t, y: t.cur, name: "current (" + t.mode + ")", line: { color: c }, xaxis: "x", yaxis: "y2", legendgroup: t.mode, showlegend: false });
      data.push({ x: t.t, y: t.pa, name: "p A (" + t.mode + ")", line: { color: c }, xaxis: "x", yaxis: "y3", legendgroup: t.mode, showlegend: false });
      data.push({ x: t.t, y: t.pb, name: "p B (" + t.mode + ")", line: { color: c, dash: "dot" }, xaxis: "x", yaxis: "y3", legendgroup: t.mode, showlegend: false });
      data.push({ x: t.t, y: t.pacc, name: "accumulator (" + t.mode + ")", line: { color: c, dash: "longdash", width: 1 }, xaxis: "x", yaxis: "y3", legendgroup: t.mode, showlegend: false });
    });
    data.forEach((t) => { t.type = "scatter"; t.mode = "lines"; t.hovertemplate = "%{y:.4~r}<extra>" + t.name + "</extra>"; });
    const ax = (title) => ({ title: { text: title }, exponentformat: "none", automargin: true });
    const layout = {
      title: { text: "Design " + d.index + ": " + R.scenario + " (pressures: solid A, dotted B, dashed accumulator)" },
      grid: { rows: 3, columns: 1, shared_xaxes: true, pattern: "coupled" },
      xaxis: ax("time (s)"), yaxis: ax("angle (°)"), yaxis2: ax("current (A)"), yaxis3: ax("pressure (MPa)"),
      height: 720, hovermode: "x unified", legend: { orientation: "h", y: -0.1 },
      shapes: [{ type: "rect", xref: "x", yref: "paper", x0: R.transient_s, x1: R.transient_s, y0: 0, y1: 1, line: { color: "#999", dash: "dot" } }],
      annotations: [{ xref: "x", yref: "paper", x: R.transient_s, y: 1, yanchor: "bottom", text: "scored window →", showarrow: false, font: { size: 10, color: "#666" } }],
    };
    return Plotly.react("trace-plot", data, layout, config);
  }

  // Two panels on one log-frequency axis: gain (dB) over phase (°), a line per mode; the
  // row's three bandwidths as markers on each curve (hover: which, in Hz), the criterion's
  // −3 dB and −45° and the requirement's frequency dashed.
  function bodePlot(d) {
    const b = d.bode;
    if (!b) return Promise.resolve();
    const colors = ["#1f77b4", "#2ca02c", "#9467bd"];
    const kinds = [
      { symbol: "circle", color: "#17becf" },
      { symbol: "diamond", color: "#ff7f0e" },
      { symbol: "square", color: "#8c564b" },
    ];
    // Linear interpolation in log f of y over b.f at x.
    const at = (y, x) => {
      const f = b.f;
      if (x <= f[0]) return y[0];
      for (let i = 1; i < f.length; i++) {
        if (x <= f[i]) {
          const w = Math.log(x / f[i - 1]) / Math.log(f[i] / f[i - 1]);
          return y[i - 1] + w * (y[i] - y[i - 1]);
        }
      }
      return y[y.length - 1];
    };
    const data = [];
    const notes = [];
    b.modes.forEach((m, k) => {
      if (m.error) { notes.push(m.mode + ": " + m.error); return; }
      const c = colors[k % colors.length];
      data.push({ x: b.f, y: m.gain_db, name: m.mode, legendgroup: m.mode, line: { color: c }, xaxis: "x", yaxis: "y",
        hovertemplate: "%{x:.3~r} Hz: %{y:.2f} dB<extra>" + esc(m.mode) + "</extra>" });
      data.push({ x: b.f, y: m.phase_deg, name: m.mode, legendgroup: m.mode, showlegend: false, line: { color: c }, xaxis: "x", yaxis: "y2",
        hovertemplate: "%{x:.3~r} Hz: %{y:.1f}°<extra>" + esc(m.mode) + "</extra>" });
      m.bandwidths.forEach((w, j) => {
        if (w.hz === null || w.hz === undefined) return;
        // Filled by the kind of bandwidth, ringed in the mode's colour.
        const mk = { symbol: kinds[j].symbol, color: kinds[j].color, size: 11, line: { color: c, width: 2.5 } };
        const text = esc(w.label) + " (" + esc(m.mode) + "): " + fmt(w.hz) + " Hz";
        data.push({ x: [w.hz], y: [at(m.gain_db, w.hz)], mode: "markers", marker: mk, name: w.label, legendgroup: "bw" + j,
          showlegend: k === 0, xaxis: "x", yaxis: "y", hovertemplate: text + "<br>%{y:.2f} dB<extra></extra>" });
        data.push({ x: [w.hz], y: [at(m.phase_deg, w.hz)], mode: "markers", marker: mk, name: w.label, legendgroup: "bw" + j,
          showlegend: false, xaxis: "x", yaxis: "y2", hovertemplate: text + "<br>%{y:.1f}°<extra></extra>" });
      });
      if (m.phase_margin_deg !== null) notes.push(m.mode + ": phase margin " + fmt(m.phase_margin_deg) + "° at " + fmt(m.crossover_hz) + " Hz");
    });
    // Reference lines as traces (data coordinates on the log axis).
    const ok = b.modes.filter((m) => !m.error);
    const span = (key) => {
      const all = [].concat(...ok.map((m) => m[key])).filter((v) => Number.isFinite(v));
      return all.length ? [Math.min(...all), Math.max(...all)] : [0, 1];
    };
    const [g0, g1] = span("gain_db");
    const [p0, p1] = span("phase_deg");
    const f0 = b.f[0], f1 = b.f[b.f.length - 1];
    const dash = { color: "#888", dash: "dash", width: 1 };
    const ref = (x, y, yaxis, name, show) => ({ x: x, y: y, yaxis: yaxis, xaxis: "x", name: name, legendgroup: name, showlegend: show, line: dash, hoverinfo: "skip" });
    data.push(ref([f0, f1], [-3.0103, -3.0103], "y", "−3 dB / −45° (criterion)", true));
    data.push(ref([f0, f1], [-45, -45], "y2", "−3 dB / −45° (criterion)", false));
    if (b.requirement_hz >= f0 && b.requirement_hz <= f1) {
      const rq = { color: "#444", dash: "dot", width: 1 };
      data.push(Object.assign(ref([b.requirement_hz, b.requirement_hz], [Math.min(g0, -3.0103), Math.max(g1, 0)], "y", "requirement " + fmt(b.requirement_hz) + " Hz", true), { line: rq }));
      data.push(Object.assign(ref([b.requirement_hz, b.requirement_hz], [Math.min(p0, -45), Math.max(p1, 0)], "y2", "requirement " + fmt(b.requirement_hz) + " Hz", false), { line: rq }));
    }
    data.forEach((t) => { t.type = "scatter"; if (!t.mode) t.mode = "lines"; });
    const ax = (title) => ({ title: { text: title }, exponentformat: "none", automargin: true });
    const xa = ax("frequency (Hz)");
    xa.type = "log";
    const layout = {
      title: { text: "Design " + d.index + ": Bode plot of the linearised closed loop δ/δ_cmd" + (notes.length ? "<br><sub>" + esc(notes.join("; ")) + "</sub>" : "") },
      grid: { rows: 2, columns: 1, pattern: "coupled" },
      xaxis: xa, yaxis: ax("gain (dB)"), yaxis2: ax("phase (°)"),
      height: 620, hovermode: "closest", legend: { orientation: "h", y: -0.12 },
    };
    return Plotly.react("bode-plot", data, layout, config);
  }

  function select(r) {
    const d = R.front[r];
    if (!d) return Promise.resolve();
    document.querySelectorAll("#front-table tbody tr").forEach((tr) => tr.classList.toggle("sel", Number(tr.dataset.r) === r));
    const el = document.getElementById("details");
    let h = "<h3>Front design " + d.index + "</h3><div class='cols'>";
    h += "<div><h4>Design variables</h4>" + table(["variable", "value", "unit"], d.vars) + "</div>";
    h += "<div><h4>Objectives and metrics (worst mode)</h4>" + table(["output", "value", "unit"], d.outputs) + "</div>";
    h += "<div><h4>Sizing summary</h4>" + table(["quantity", "value", "unit"], d.sizing) + "</div>";
    if (d.modes) h += "<div><h4>Metrics per mode</h4>" + table(d.modes.head, d.modes.rows) + "</div>";
    h += "</div>";
    if (d.blocked && d.blocked.length) h += "<h4>Limits a 1 % move runs into</h4><ul class='blocked'>" + d.blocked.map((b) => "<li>" + esc(b) + "</li>").join("") + "</ul>";
    if (!d.traces) h += "<p class='note'>No trace: the report analyses " + R.detail_count + " of the " + R.front.length + " front designs (evenly spaced along the front).</p>";
    el.innerHTML = h;
    document.getElementById("trace-plot").style.display = d.traces ? "" : "none";
    document.getElementById("bode-plot").style.display = d.bode ? "" : "none";
    const bn = document.getElementById("bode-note");
    if (bn) bn.style.display = d.bode ? "" : "none";
    window.mehaSelected = d.index;
    return Promise.all([d.traces ? tracePlot(d) : null, bodePlot(d)]);
  }

  function sortable() {
    const t = document.getElementById("front-table");
    if (!t) return;
    t.querySelectorAll("th").forEach((th, c) => {
      th.addEventListener("click", () => {
        const asc = th.dataset.dir !== "asc";
        t.querySelectorAll("th").forEach((x) => { delete x.dataset.dir; });
        th.dataset.dir = asc ? "asc" : "desc";
        const body = t.tBodies[0];
        const rows = Array.from(body.rows);
        const key = (tr) => { const v = tr.cells[c].dataset.v; return v === "" || v === undefined ? NaN : Number(v); };
        rows.sort((a, b) => { const x = key(a), y = key(b); if (isNaN(x)) return 1; if (isNaN(y)) return -1; return asc ? x - y : y - x; });
        rows.forEach((r) => body.appendChild(r));
      });
    });
    t.querySelectorAll("tbody tr").forEach((tr) => tr.addEventListener("click", () => {
      select(Number(tr.dataset.r));
      document.getElementById("details-section").scrollIntoView({ behavior: "smooth" });
    }));
  }

  const draws = [];
  for (const [id, fig] of Object.entries(R.figures)) {
    const el = document.getElementById(id);
    if (el) draws.push(Plotly.newPlot(el, fig.data, fig.layout, config));
  }
  Promise.all(draws).then(() => {
    const front = document.getElementById("front-plot");
    if (front && front.on) {
      front.on("plotly_click", (ev) => {
        const p = ev.points.find((q) => q.data.uid === "front");
        if (p) select(p.pointIndex);
      });
    }
    // A search's history: its front points are the front's rows, in order.
    const gens = document.getElementById("generations-plot");
    if (gens && gens.on) {
      gens.on("plotly_click", (ev) => {
        const p = ev.points.find((q) => q.data.uid === "front-generations");
        if (p) select(p.pointIndex);
      });
    }
    sortable();
    return R.front.length ? select(0) : null;
  }).then(() => { window.mehaReady = true; })
    .catch((e) => { console.error("meha report: " + e); });
})();
