#include "contactfusion/predictor/validation_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {
namespace {

using Json = nlohmann::ordered_json;

// Quanta of the rounding (per unit): 1e-6 m, 1e-6 s, 1e-6 for unit vectors, 1e-4 for rates
// and likelihoods.
constexpr double kPerMetre = 1e6;
constexpr double kPerSecond = 1e6;
constexpr double kPerUnit = 1e6;
constexpr double kPerRate = 1e4;
constexpr double kPerLikelihood = 1e4;
constexpr double kPerTimingSecond = 1e3;

// Rounds to 1/per_unit. Dividing by the integer count (rather than multiplying by the quantum)
// gives the double nearest to the decimal, which nlohmann prints in its shortest form; -0
// becomes 0 and NaN stays NaN (printed as null).
double Round(double value, double per_unit) {
  if (!std::isfinite(value)) return value;
  const double rounded = std::round(value * per_unit) / per_unit;
  return rounded == 0.0 ? 0.0 : rounded;
}

Json Point(const Eigen::Vector3d& p, double per_unit = kPerMetre) {
  return Json::array({Round(p.x(), per_unit), Round(p.y(), per_unit), Round(p.z(), per_unit)});
}

Json Points(const std::vector<Eigen::Vector3d>& points) {
  Json out = Json::array();
  for (const Eigen::Vector3d& p : points) out.push_back(Point(p));
  return out;
}

std::string Dump(const Json& json, int indent) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  CF_THROW_UNLESS(out.good(), path, ": cannot open for writing");
  out << text;
  out.flush();
  CF_THROW_UNLESS(out.good(), path, ": write failed");
}

std::string ReadScript(const std::string& path, const char* package) {
  std::ifstream in(path, std::ios::binary);
  CF_THROW_UNLESS(in.good(), path, ": cannot read this JavaScript file for report.html (install the Debian package ",
                  package, ")");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---- Table cells (shared by the terminal and HTML tables) ----

std::string Format(const char* format, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a);
  return buffer;
}

std::string Format(const char* format, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

const char* const kDash = "\u2014";

std::string DetectedCell(int detected, int total) {
  const std::string count = std::to_string(detected) + "/" + std::to_string(total);
  if (total <= 0) return count + " (" + kDash + ")";
  return count + " (" + Format("%.0f%%", 100.0 * detected / total) + ")";
}

std::string CentimetreCell(double metres) {
  return std::isfinite(metres) ? Format("%.2f", 100.0 * metres) : kDash;
}

struct TableCells {
  std::vector<std::string> header;
  std::vector<bool> paper_column;  // per column: the paper's figure (shaded in HTML)
  std::vector<std::vector<std::string>> rows;
};

TableCells MakeTableCells(const ValidationResults& results) {
  TableCells cells;
  cells.header = {"Row",           "Detected",         "\u03b5 [cm]",          "\u03c3 [cm]",
                  "False/s",       "Paper detected",   "Paper \u03b5 [cm]",    "Paper \u03c3 [cm]"};
  cells.paper_column = {false, false, false, false, false, true, true, true};
  for (const RowResult& row : results.rows) {
    std::vector<std::string> line;
    line.push_back(row.name);
    line.push_back(DetectedCell(row.detected, row.total));
    const bool any = row.detected > 0;
    line.push_back(any && std::isfinite(row.error_mean_m) && std::isfinite(row.error_sd_m)
                       ? Format("%.2f \u00b1 %.2f", 100.0 * row.error_mean_m, 100.0 * row.error_sd_m)
                       : kDash);
    line.push_back(any ? CentimetreCell(row.sigma_mean_m) : kDash);
    line.push_back(std::isfinite(row.false_per_s) ? Format("%.3f", row.false_per_s) : kDash);
    if (row.paper) {
      line.push_back(DetectedCell(row.paper->detected, row.paper->total));
      line.push_back(CentimetreCell(row.paper->error_m));
      line.push_back(CentimetreCell(row.paper->sigma_m));
    } else {
      line.insert(line.end(), 3, kDash);
    }
    cells.rows.push_back(std::move(line));
  }
  return cells;
}

std::string SeedList(const std::vector<int>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size(); ++i) out += (i > 0 ? ", " : "") + std::to_string(seeds[i]);
  return out.empty() ? kDash : out;
}

std::string Summary(const ValidationResults& results) {
  const std::size_t touches = results.touches.size();
  return "Scenario " + results.scenario + ", seeds " + SeedList(results.seeds) + ": " + std::to_string(touches) +
         (touches == 1 ? " touch, " : " touches, ") + std::to_string(results.dropped) + " dropped, " +
         std::to_string(results.two_region_touches) + " with two or more contact regions";
}

// Terminal columns: UTF-8 code points (all characters used here are one column wide).
std::size_t DisplayWidth(const std::string& text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// ---- HTML ----

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A script's text must not end the <script> element early: "</script" (any case) becomes
// "<\/script", which means the same inside JavaScript strings and regular expressions.
std::string EscapeScript(const std::string& code) {
  std::string lower = code;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  std::string out;
  out.reserve(code.size());
  std::size_t from = 0;
  for (std::size_t at = lower.find("</script"); at != std::string::npos; at = lower.find("</script", at + 1)) {
    out.append(code, from, at - from);
    out += "<\\/";
    from = at + 2;
  }
  out.append(code, from, std::string::npos);
  return out;
}

// JSON inside <script type="application/json">: '<', '>' and '&' can only occur in strings,
// where their \u escapes mean the same, so no "</script" or "<!--" can appear.
std::string EscapeJsonForHtml(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

int ClassIndex(ViewVoxel::Class cls) {
  switch (cls) {
    case ViewVoxel::Class::kDiscarded: return 0;
    case ViewVoxel::Class::kAboveThreshold: return 1;
    case ViewVoxel::Class::kContact: return 2;
  }
  return 0;
}

// views: [{"touch", "row", "voxel_size", "voxels": [[x, y, z, class, likelihood]], "contacts",
// "ground_truth"}], class 0 discarded, 1 above threshold, 2 contact.
Json ViewsJson(const ValidationResults& results) {
  Json views = Json::array();
  for (std::size_t i = 0; i < results.views.size(); ++i) {
    const TouchView& view = results.views[i];
    CF_THROW_UNLESS(view.touch >= 0 && static_cast<std::size_t>(view.touch) < results.touches.size(), "views[", i,
                    "].touch: got ", view.touch, ", expected an index into the ", results.touches.size(), " touches");
    CF_THROW_UNLESS(view.voxel_size > 0, "views[", i, "].voxel_size: got ", view.voxel_size, ", expected > 0");
    Json voxels = Json::array();
    for (const ViewVoxel& voxel : view.voxels) {
      voxels.push_back(Json::array({Round(voxel.p_W.x(), kPerMetre), Round(voxel.p_W.y(), kPerMetre),
                                    Round(voxel.p_W.z(), kPerMetre), ClassIndex(voxel.cls),
                                    Round(voxel.likelihood, kPerLikelihood)}));
    }
    Json out;
    out["touch"] = view.touch;
    out["row"] = view.row;
    out["voxel_size"] = Round(view.voxel_size, kPerMetre);
    out["voxels"] = std::move(voxels);
    out["contacts"] = Points(view.contacts_W);
    out["ground_truth"] = Points(view.ground_truth_W);
    views.push_back(std::move(out));
  }
  return views;
}

std::string TableHtml(const ValidationResults& results) {
  const TableCells cells = MakeTableCells(results);
  std::ostringstream html;
  html << "<table id=\"results-table\">\n<thead><tr>";
  for (std::size_t c = 0; c < cells.header.size(); ++c) {
    html << "<th" << (cells.paper_column[c] ? " class=\"paper\"" : "") << ">" << EscapeHtml(cells.header[c])
         << "</th>";
  }
  html << "</tr></thead>\n<tbody>\n";
  for (const std::vector<std::string>& row : cells.rows) {
    html << "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const char* cls = c == 0 ? " class=\"name\"" : cells.paper_column[c] ? " class=\"paper\"" : "";
      html << "<td" << cls << ">" << EscapeHtml(row[c]) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</tbody>\n</table>\n";
  return html.str();
}

const char* const kReportCss = R"css(
body { margin: 16px 24px; font: 14px/1.35 sans-serif; color: #333333; background: #ffffff; }
h1 { font-size: 20px; margin: 0 0 4px; }
h2 { font-size: 15px; margin: 0 0 6px; }
.summary { margin: 0 0 10px; color: #555555; }
table { border-collapse: collapse; margin-bottom: 14px; }
th, td { padding: 3px 10px; border-bottom: 1px solid #dddddd; text-align: right; white-space: nowrap; }
th { background: #eeeeee; }
td.name, th:first-child { text-align: left; }
.paper { background: #f6f6f6; color: #666666; }
.panels { display: grid; grid-template-columns: minmax(0, 1.15fr) minmax(0, 1fr); gap: 16px; }
.chart-box { position: relative; height: 440px; }
.view-controls { margin-bottom: 6px; }
#view-box { position: relative; height: 440px; border: 1px solid #cccccc; }
#view-box canvas { display: block; }
.status { margin: 4px 0; color: #555555; }
#webgl-status { position: absolute; left: 6px; top: 4px; right: 6px; margin: 0; font-size: 12px; }
#webgl-status.unavailable { left: 0; right: 0; top: 40%; bottom: auto; text-align: center;
                            font-size: 16px; color: #a00000; background: none; }
.legend span { display: inline-block; margin-right: 12px; }
.legend i { display: inline-block; width: 11px; height: 11px; margin-right: 4px; vertical-align: -1px;
            border: 1px solid #999999; }
)css";

// The page's script: reads #report-data, draws the chart and the 3D view. Colours are part of
// the report's look and of validation_report_test's pixel checks.
const char* const kReportJs = R"js(
'use strict';

const DATA = JSON.parse(document.getElementById('report-data').textContent);

const COLOURS = {
  error: '#1f77b4',        // ε bars
  sigma: '#ff7f0e',        // σ bars
  background: 0xf4f6f8,    // 3D view
  classes: [0x000000, 0x00c000, 0xe00000],  // discarded, above threshold, contact (Fig. 3)
  contact: 0x900000,       // condensed contacts
  groundTruth: 0x0050ff,   // ground-truth contact regions
};
const CLASS_NAMES = ['discarded', 'above threshold', 'contact'];
const WEBGL_UNAVAILABLE = 'WebGL is unavailable in this browser: the 3D view cannot be drawn';

function plural(n, noun) {
  return n + ' ' + noun + (n === 1 ? '' : 's');
}

function touchLabel(t) {
  const touch = DATA.touches[t];
  return 'touch ' + (t + 1) + ' (' + touch.object + ', direction ' + touch.direction + ')';
}

// ---- Per-touch chart (Fig. 7): one group of touch slots per row, ε and σ bars in cm ----

function drawChart() {
  const status = document.getElementById('chart-status');
  if (typeof Chart === 'undefined') {
    status.textContent = 'Chart could not be drawn: Chart.js did not load';
    return;
  }
  const slots = [];   // {row, touch, detected} or null between groups
  const groups = [];  // {name, first, last} slot indices
  DATA.rows.forEach((row, r) => {
    if (r > 0) slots.push(null);
    const first = slots.length;
    DATA.touches.forEach((touch, t) => {
      if (touch.dropped || touch.rows.length <= r) return;
      slots.push({row: r, touch: t, result: touch.rows[r]});
    });
    if (slots.length > first) groups.push({name: row.name, first: first, last: slots.length - 1});
  });
  const valueOf = (key) => slots.map((s) => (s && s.result.detected && s.result[key] !== null ?
                                             100 * s.result[key] : null));

  // Row names under each group, and a grey × for touches the row did not detect.
  const groupLabels = {
    id: 'groupLabels',
    afterDraw(chart) {
      const ctx = chart.ctx;
      const x = chart.scales.x;
      ctx.save();
      ctx.textAlign = 'center';
      ctx.fillStyle = '#333333';
      // Each row's name within its own group's width: wrapped at spaces onto up to three
      // lines, the font stepping down until the longest word fits (nine names, narrow chart).
      groups.forEach((g) => {
        const left = x.getPixelForValue(g.first), right = x.getPixelForValue(g.last);
        const width = Math.max(20, right - left + 4);
        let size = 10, lines = [];
        for (; size >= 7; --size) {
          ctx.font = 'bold ' + size + 'px sans-serif';
          lines = [];
          g.name.split(' ').forEach((word) => {
            const last = lines.length ? lines[lines.length - 1] + ' ' + word : null;
            if (last !== null && ctx.measureText(last).width <= width) lines[lines.length - 1] = last;
            else lines.push(word);
          });
          if (lines.length <= 3 && lines.every((l) => ctx.measureText(l).width <= width)) break;
        }
        const lineHeight = size + 2;
        lines.slice(0, 3).forEach((line, k) => {
          ctx.fillText(line, (left + right) / 2, chart.height - 4 - (Math.min(lines.length, 3) - 1 - k) * lineHeight);
        });
      });
      ctx.font = '12px sans-serif';
      ctx.fillStyle = '#999999';
      slots.forEach((s, i) => {
        if (s && !s.result.detected) ctx.fillText('\u00d7', x.getPixelForValue(i), chart.chartArea.bottom - 3);
      });
      ctx.restore();
    },
  };

  try {
    new Chart(document.getElementById('touch-chart'), {
      type: 'bar',
      data: {
        labels: slots.map((s) => (s ? String(s.touch + 1) : '')),
        datasets: [
          {label: '\u03b5 (cm)', data: valueOf('error_m'), backgroundColor: COLOURS.error},
          {label: '\u03c3 (cm)', data: valueOf('sigma_m'), backgroundColor: COLOURS.sigma},
        ],
      },
      options: {
        animation: false,
        responsive: true,
        maintainAspectRatio: false,
        layout: {padding: {bottom: 40}},
        scales: {
          x: {ticks: {autoSkip: true, maxRotation: 0}, grid: {display: false},
              title: {display: true, text: 'touch (× not detected)'}},
          y: {beginAtZero: true, title: {display: true, text: 'cm'}},
        },
        plugins: {
          tooltip: {callbacks: {title: (items) => {
            const s = slots[items[0].dataIndex];
            return s ? DATA.rows[s.row].name + ', ' + touchLabel(s.touch) : '';
          }}},
        },
      },
      plugins: [groupLabels],
    });
    status.textContent = 'Chart drawn: ' + DATA.rows.length + ' rows, ' +
                         slots.filter((s) => s).length + ' touch slots';
  } catch (e) {
    status.textContent = 'Chart could not be drawn: ' + e.message;
  }
}

// ---- 3D view (Fig. 3): voxels of the hypothesis space, contacts and ground truth ----

// A WebGL renderer, or null when this browser has no WebGL.
function createRenderer() {
  if (typeof THREE === 'undefined') return null;
  let gl = null;
  try {
    const probe = document.createElement('canvas');
    gl = probe.getContext('webgl') || probe.getContext('experimental-webgl');
  } catch (e) {
    gl = null;
  }
  if (!gl) return null;
  try {
    return new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  } catch (e) {
    return null;
  }
}

function instancedBoxes(points, size, colour) {
  const geometry = new THREE.BoxBufferGeometry(size, size, size);
  const mesh = new THREE.InstancedMesh(geometry, new THREE.MeshLambertMaterial({color: colour}), points.length);
  const matrix = new THREE.Matrix4();
  points.forEach((p, i) => mesh.setMatrixAt(i, matrix.makeTranslation(p[0], p[1], p[2])));
  mesh.instanceMatrix.needsUpdate = true;
  mesh.frustumCulled = false;
  return mesh;
}

// Markers drawn over the voxels (no depth test) so they stay visible inside voxel clusters.
function spheres(points, radius, colour) {
  const group = new THREE.Group();
  const geometry = new THREE.SphereBufferGeometry(radius, 20, 14);
  const material = new THREE.MeshLambertMaterial({color: colour, depthTest: false});
  points.forEach((p) => {
    const sphere = new THREE.Mesh(geometry, material);
    sphere.position.set(p[0], p[1], p[2]);
    sphere.renderOrder = 1;
    group.add(sphere);
  });
  return group;
}

function boundingSphere(view) {
  const box = new THREE.Box3();
  const add = (p) => box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2]));
  view.voxels.forEach(add);
  view.contacts.forEach(add);
  view.ground_truth.forEach(add);
  if (box.isEmpty()) return {center: new THREE.Vector3(), radius: 0.05};
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.5 * box.getSize(new THREE.Vector3()).length(), 2 * view.voxel_size);
  return {center: center, radius: radius};
}

function drawViews() {
  const status = document.getElementById('webgl-status');
  const box = document.getElementById('view-box');
  const select = document.getElementById('view-select');
  const showDiscarded = document.getElementById('show-discarded');
  if (DATA.views.length === 0) {
    status.textContent = 'No 3D views in this run';
    select.disabled = true;
    return;
  }
  DATA.views.forEach((view, i) => {
    const option = document.createElement('option');
    option.value = String(i);
    option.textContent = touchLabel(view.touch) + ' \u2014 ' + view.row;
    select.appendChild(option);
  });
  const renderer = createRenderer();
  if (renderer === null) {
    status.textContent = WEBGL_UNAVAILABLE;
    status.classList.add('unavailable');
    select.disabled = true;
    showDiscarded.disabled = true;
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  box.insertBefore(renderer.domElement, status);

  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
  camera.up.set(0, 0, 1);  // z up, as the robot's world frame
  const orbit = {azimuth: -0.9, elevation: 0.5, distance: 1, center: new THREE.Vector3()};
  let scene = null;

  function render() {
    const width = box.clientWidth;
    const height = box.clientHeight;
    renderer.setSize(width, height);
    camera.aspect = width / height;
    const ce = Math.cos(orbit.elevation);
    camera.position.set(orbit.center.x + orbit.distance * ce * Math.cos(orbit.azimuth),
                        orbit.center.y + orbit.distance * ce * Math.sin(orbit.azimuth),
                        orbit.center.z + orbit.distance * Math.sin(orbit.elevation));
    camera.near = orbit.distance / 100;
    camera.far = orbit.distance * 10;
    camera.updateProjectionMatrix();
    camera.lookAt(orbit.center);
    renderer.render(scene, camera);
  }

  function show(index) {
    const view = DATA.views[index];
    scene = new THREE.Scene();
    scene.background = new THREE.Color(COLOURS.background);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(0.6, -1.0, 1.4);
    scene.add(sun);
    const counts = [0, 0, 0];
    COLOURS.classes.forEach((colour, c) => {
      const points = view.voxels.filter((v) => v[3] === c);
      counts[c] = points.length;
      if (points.length > 0 && (c !== 0 || showDiscarded.checked)) {
        scene.add(instancedBoxes(points, 0.9 * view.voxel_size, colour));
      }
    });
    scene.add(spheres(view.contacts, 1.2 * view.voxel_size, COLOURS.contact));
    scene.add(spheres(view.ground_truth, 1.2 * view.voxel_size, COLOURS.groundTruth));
    const bounds = boundingSphere(view);
    orbit.center.copy(bounds.center);
    orbit.distance = 0.9 * bounds.radius / Math.sin(camera.fov * Math.PI / 360);
    render();
    status.textContent = '3D view: ' + view.voxels.length + ' voxels (' +
                         counts.map((n, c) => n + ' ' + CLASS_NAMES[c]).join(', ') + '), ' +
                         plural(view.contacts.length, 'condensed contact') + ', ' +
                         plural(view.ground_truth.length, 'ground-truth region');
  }

  // Drag to orbit, wheel to zoom.
  let drag = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { drag = {x: e.clientX, y: e.clientY}; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (drag === null) return;
    orbit.azimuth -= 0.01 * (e.clientX - drag.x);
    orbit.elevation = Math.max(-1.5, Math.min(1.5, orbit.elevation + 0.01 * (e.clientY - drag.y)));
    drag = {x: e.clientX, y: e.clientY};
    render();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.distance *= e.deltaY > 0 ? 1.1 : 1 / 1.1;
    render();
  }, {passive: false});
  window.addEventListener('resize', render);
  select.addEventListener('change', () => show(Number(select.value)));
  showDiscarded.addEventListener('change', () => show(Number(select.value)));
  show(0);
}

drawChart();
drawViews();
)js";

}  // namespace

Json ResultsJson(const ValidationResults& results) {
  Json json;
  json["scenario"] = results.scenario;
  json["seeds"] = results.seeds;
  auto row_json = [](const RowResult& row, bool with_paper) {
    Json out;
    out["name"] = row.name;
    out["detected"] = row.detected;
    out["total"] = row.total;
    out["error_mean_m"] = Round(row.error_mean_m, kPerMetre);
    out["error_sd_m"] = Round(row.error_sd_m, kPerMetre);
    out["sigma_mean_m"] = Round(row.sigma_mean_m, kPerMetre);
    out["false_per_s"] = Round(row.false_per_s, kPerRate);
    if (with_paper && row.paper) {
      out["paper"] = Json::object({{"detected", row.paper->detected},
                      {"total", row.paper->total},
                      {"error_m", Round(row.paper->error_m, kPerMetre)},
                      {"sigma_m", Round(row.paper->sigma_m, kPerMetre)}});
    }
    return out;
  };
  Json rows = Json::array();
  for (const RowResult& row : results.rows) rows.push_back(row_json(row, true));
  json["rows"] = std::move(rows);
  // Each seed's own rows, so the medians above can be checked (and the spread seen).
  Json per_seed = Json::array();
  for (std::size_t k = 0; k < results.seed_rows.size(); ++k) {
    Json seed_rows = Json::array();
    for (const RowResult& row : results.seed_rows[k]) seed_rows.push_back(row_json(row, false));
    per_seed.push_back(Json::object({{"seed", k < results.seeds.size() ? Json(results.seeds[k]) : Json()},
                                     {"rows", std::move(seed_rows)}}));
  }
  json["seed_rows"] = std::move(per_seed);
  Json touches = Json::array();
  for (std::size_t i = 0; i < results.touches.size(); ++i) {
    const TouchResult& touch = results.touches[i];
    CF_THROW_UNLESS(touch.rows.size() == results.rows.size() || (touch.dropped && touch.rows.empty()), "touches[", i,
                    "] (", touch.object, ", direction ", touch.direction, "): got ", touch.rows.size(),
                    " row results, expected ", results.rows.size(), " (one per row; none if dropped)");
    Json out;
    out["object"] = touch.object;
    out["direction"] = touch.direction;
    out["approach"] = Point(touch.approach_W, kPerUnit);
    out["dropped"] = touch.dropped;
    out["drop_reason"] = touch.drop_reason;
    out["ground_truth"] = Points(touch.ground_truth_W);
    out["stop_time_s"] = Round(touch.stop_time_s, kPerSecond);
    Json touch_rows = Json::array();
    for (std::size_t r = 0; r < touch.rows.size(); ++r) {
      const TouchRowResult& result = touch.rows[r];
      touch_rows.push_back(Json::object({{"name", results.rows[r].name},
                            {"detected", result.detected},
                            {"error_m", Round(result.error_m, kPerMetre)},
                            {"sigma_m", Round(result.sigma_m, kPerMetre)},
                            {"contacts", result.contacts}}));
    }
    out["rows"] = std::move(touch_rows);
    touches.push_back(std::move(out));
  }
  json["touches"] = std::move(touches);
  json["dropped"] = results.dropped;
  json["two_region_touches"] = results.two_region_touches;
  return json;
}

void WriteResultsJson(const ValidationResults& results, const std::string& path) {
  WriteFile(path, Dump(ResultsJson(results), 2) + "\n");
}

void WriteTimingJson(const ValidationTiming& timing, const std::string& path) {
  Json json;
  json["total_s"] = Round(timing.total_s, kPerTimingSecond);
  json["simulation_s"] = Round(timing.simulation_s, kPerTimingSecond);
  json["fusion_s"] = Round(timing.fusion_s, kPerTimingSecond);
  json["jobs"] = timing.jobs;
  WriteFile(path, Dump(json, 2) + "\n");
}

std::string TableText(const ValidationResults& results) {
  const TableCells cells = MakeTableCells(results);
  std::vector<std::size_t> widths(cells.header.size(), 0);
  auto measure = [&widths](const std::vector<std::string>& line) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], DisplayWidth(line[c]));
  };
  measure(cells.header);
  for (const auto& line : cells.rows) measure(line);
  // Names left-aligned, figures right-aligned, two spaces between columns.
  auto print = [&widths](const std::vector<std::string>& line) {
    std::string out;
    for (std::size_t c = 0; c < line.size(); ++c) {
      const std::string pad(widths[c] - DisplayWidth(line[c]), ' ');
      if (c > 0) out += "  ";
      out += c == 0 ? line[c] + pad : pad + line[c];
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::size_t total_width = 0;
  for (std::size_t w : widths) total_width += w;
  total_width += 2 * (widths.size() - 1);
  std::string text = Summary(results) + "\n";
  text += print(cells.header);
  text += std::string(total_width, '-') + "\n";
  for (const auto& line : cells.rows) text += print(line);
  return text;
}

void WriteReportHtml(const ValidationResults& results, const std::string& path, const ReportScripts& scripts) {
  const std::string three_js = ReadScript(scripts.three_js, "libjs-three");
  const std::string chart_js = ReadScript(scripts.chart_js, "libjs-chart.js");
  Json data = ResultsJson(results);
  data["views"] = ViewsJson(results);

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>contactfusion validation: " << EscapeHtml(results.scenario) << "</title>\n"
       << "<style>" << kReportCss << "</style>\n</head>\n<body>\n"
       << "<h1>contactfusion validation: " << EscapeHtml(results.scenario) << "</h1>\n"
       << "<p class=\"summary\">" << EscapeHtml(Summary(results)) << "</p>\n"
       << TableHtml(results)
       << "<div class=\"panels\">\n"
       << "<section id=\"chart-panel\">\n<h2>Per-touch error \u03b5 and spread \u03c3 (cf. the paper's Fig. 7)</h2>\n"
       << "<div class=\"chart-box\"><canvas id=\"touch-chart\"></canvas></div>\n"
       << "<p id=\"chart-status\" class=\"status\">Chart not drawn (the page's script did not run)</p>\n"
       << "</section>\n"
       << "<section id=\"view-panel\">\n<h2>Hypothesis space at the measuring cycle (cf. the paper's Fig. 3)</h2>\n"
       << "<div class=\"view-controls\"><label>View <select id=\"view-select\"></select></label>\n"
       << "<label><input type=\"checkbox\" id=\"show-discarded\" checked> discarded voxels</label></div>\n"
       << "<div id=\"view-box\"><p id=\"webgl-status\" class=\"status\">3D view not drawn "
       << "(the page's script did not run)</p></div>\n"
       << "<div class=\"legend\">"
       << "<span><i style=\"background:#000000\"></i>discarded</span>"
       << "<span><i style=\"background:#00c000\"></i>above threshold</span>"
       << "<span><i style=\"background:#e00000\"></i>contact voxel</span>"
       << "<span><i style=\"background:#900000;border-radius:6px\"></i>condensed contact</span>"
       << "<span><i style=\"background:#0050ff;border-radius:6px\"></i>ground truth</span>"
       << "</div>\n</section>\n</div>\n"
       << "<script type=\"application/json\" id=\"report-data\">" << EscapeJsonForHtml(Dump(data, -1))
       << "</script>\n"
       << "<script>\n" << EscapeScript(three_js) << "\n</script>\n"
       << "<script>\n" << EscapeScript(chart_js) << "\n</script>\n"
       << "<script>" << EscapeScript(kReportJs) << "</script>\n"
       << "</body>\n</html>\n";
  WriteFile(path, html.str());
}

}  // namespace contactfusion::predictor
