'use strict';

const DATA = JSON.parse(document.getElementById('report-data').textContent);

const COLOURS = {
  error: '#1f77b4',        // ε bars
  sigma: '#ff7f0e',        // σ bars
  background: 0xf4f6f8,    // 3D view
  classes: [0x000000, 0x00c000, 0xe00000],  // discarded, above threshold, contact (Fig. 3)
  contact: 0x900000,       // condensed contacts
  groundTruth: 0x0050ff,   // ground-truth contact regions
  hand: 0x7a8a9a,          // the hand's links, where the service believes them
  object: 0xc89a50,        // objects at their true poses
  believed: 0x404040,      // objects where the mirror believes them (wireframe)
  rows: ['#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf', '#393b79', '#637939'],  // not the ε / σ colours
};
const CLASS_NAMES = ['discarded', 'above threshold', 'contact'];
const WEBGL_UNAVAILABLE = 'WebGL is unavailable in this browser: the 3D view cannot be drawn';

function plural(n, noun, nouns) {
  return n + ' ' + (n === 1 ? noun : (nouns || noun + 's'));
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

// createRenderer() and orbitView() come from view3d.js, inlined before this script.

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

// A pose sent as the 3 × 4 matrix [R | t], row by row.
function poseMatrix(p) {
  return new THREE.Matrix4().set(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], 0, 0, 0, 1);
}

function shapeGeometry(shape) {
  switch (shape.kind) {
    case 'box': return new THREE.BoxBufferGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'cylinder': return new THREE.CylinderBufferGeometry(shape.radius, shape.radius, shape.length, 32).rotateX(Math.PI / 2);
    case 'sphere': return new THREE.SphereBufferGeometry(shape.radius, 20, 14);
    case 'mesh': {
      const mesh = DATA.meshes[shape.mesh];
      if (!mesh) return null;
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(mesh.vertices, 3));
      geometry.setIndex(mesh.triangles);
      geometry.computeVertexNormals();
      return geometry;
    }
  }
  return null;
}

// The hand's links (translucent), the objects at their true poses (translucent) and where the
// mirror believes them (wireframe), so a reader sees which finger touched what.
function bodies(view) {
  const group = new THREE.Group();
  const materials = {
    hand: new THREE.MeshLambertMaterial({color: COLOURS.hand, transparent: true, opacity: 0.55, depthWrite: false}),
    object: new THREE.MeshLambertMaterial({color: COLOURS.object, transparent: true, opacity: 0.3, depthWrite: false}),
    believed: new THREE.MeshBasicMaterial({color: COLOURS.believed, wireframe: true, transparent: true, opacity: 0.35}),
  };
  (view.bodies || []).forEach((body) => {
    const frame = new THREE.Group();
    frame.matrixAutoUpdate = false;
    frame.matrix.copy(poseMatrix(body.pose));
    body.shapes.forEach((shape) => {
      const geometry = shapeGeometry(shape);
      if (geometry === null) return;
      const mesh = new THREE.Mesh(geometry, materials[body.role] || materials.hand);
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(poseMatrix(shape.pose));
      frame.add(mesh);
    });
    group.add(frame);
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

  let scene = null;
  const orbit = {azimuth: -0.9, elevation: 0.5, distance: 1, center: new THREE.Vector3()};
  const {camera, render} = orbitView(renderer, box, () => scene, orbit);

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
    scene.add(bodies(view));
    scene.add(spheres(view.contacts, 1.2 * view.voxel_size, COLOURS.contact));
    scene.add(spheres(view.ground_truth, 1.2 * view.voxel_size, COLOURS.groundTruth));
    const bounds = boundingSphere(view);
    orbit.center.copy(bounds.center);
    orbit.distance = 0.9 * bounds.radius / Math.sin(camera.fov * Math.PI / 360);
    render();
    status.textContent = '3D view: ' + view.voxels.length + ' voxels (' +
                         counts.map((n, c) => n + ' ' + CLASS_NAMES[c]).join(', ') + '), ' +
                         plural(view.contacts.length, 'condensed contact') + ', ' +
                         plural(view.ground_truth.length, 'ground-truth region') + ', ' +
                         plural((view.bodies || []).length, 'body', 'bodies');
  }

  select.addEventListener('change', () => show(Number(select.value)));
  showDiscarded.addEventListener('change', () => show(Number(select.value)));
  show(0);
}

// ---- Reliability diagram: per row, the share of contacts that were real against their confidence ----

function drawReliability() {
  const status = document.getElementById('reliability-status');
  if (typeof Chart === 'undefined') {
    status.textContent = 'Chart could not be drawn: Chart.js did not load';
    return;
  }
  const datasets = [{label: 'perfect calibration', data: [{x: 0, y: 0}, {x: 1, y: 1}], showLine: true,
                     borderColor: '#999999', borderDash: [4, 4], pointRadius: 0, fill: false}];
  DATA.rows.forEach((row, r) => {
    const points = (row.reliability || []).filter((b) => b.count > 0).map((b) => ({x: b.mean_confidence, y: b.matched_share, n: b.count}));
    if (points.length === 0) return;
    const colour = COLOURS.rows[r % COLOURS.rows.length];
    datasets.push({label: row.name + ' (ECE ' + row.calibration_error.toFixed(2) + ')', data: points, showLine: true,
                   borderColor: colour, backgroundColor: colour, fill: false,
                   pointRadius: points.map((p) => Math.min(8, 2 + Math.log10(p.n + 1) * 2))});
  });
  new Chart(document.getElementById('reliability-chart'), {
    type: 'scatter',
    data: {datasets: datasets},
    options: {
      animation: false,
      maintainAspectRatio: false,
      scales: {x: {min: 0, max: 1, title: {display: true, text: 'confidence (bin mean)'}},
               y: {min: 0, max: 1, title: {display: true, text: 'share of contacts that were real'}}},
      plugins: {tooltip: {callbacks: {label: (c) => c.dataset.label + ': ' + (c.raw.n !== undefined ? c.raw.n + ' contacts' : '')}}},
    },
  });
  status.textContent = 'Reliability diagram: ' + plural(datasets.length - 1, 'row') + ' (point size: contacts in the bin)';
}

drawChart();
drawReliability();
drawViews();
