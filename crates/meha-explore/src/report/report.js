// The report page: draws the figures of the embedded JSON with plotly.js, fills the
// details of a front design on click (plot or table), sorts the front table. No network.
(function () {
  "use strict";
  const R = JSON.parse(document.getElementById("meha-data").textContent);
  const config = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ["sendDataToCloud"] };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  const fmt = (v) => {
    if (v === null || v === undefined) return "–";
    if (typeof v !== "number") return esc(v);
    if (v !== 0 && (Math.abs(v) < 1e-4 || Math.abs(v) >= 1e9)) return v.toExponential(3);
    return v.toLocaleString("en-US", { maximumSignificantDigits: 5 });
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

  function bodePlot(d) {
    if (!d.bode) return Promise.resolve();
    const data = [];
    d.bode.forEach((b, m) => {
      data.push({ type: "scatter", mode: "lines", x: b.f, y: b.mag, name: "gain (" + b.mode + ")", xaxis: "x", yaxis: "y" });
      data.push({ type: "scatter", mode: "lines", x: b.f, y: b.phase, name: "phase (" + b.mode + ")", xaxis: "x", yaxis: "y2" });
    });
    const layout = {
      title: { text: "Design " + d.index + ": frequency response" },
      grid: { rows: 2, columns: 1, pattern: "coupled" },
      xaxis: { type: "log", title: { text: "frequency (Hz)" } },
      yaxis: { title: { text: "gain (dB)" } }, yaxis2: { title: { text: "phase (°)" } }, height: 520,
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
    sortable();
    return R.front.length ? select(0) : null;
  }).then(() => { window.mehaReady = true; })
    .catch((e) => { console.error("meha report: " + e); });
})();
