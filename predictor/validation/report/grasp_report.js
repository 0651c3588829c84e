// The grasping report's 3D view: one trial per controller, drawn from the embedded data
// (<script id="report-data">): the hand's path, the object's true and believed positions over
// time, the contacts the controller acted on. Drag to orbit, wheel to zoom.
'use strict';

const DATA = JSON.parse(document.getElementById('report-data').textContent);
const COLOURS = {background: 0xf7f7f7, table: 0xc8b89a, hand: 0x1f5fbf, truth: 0x1a8f3a, believed: 0xe08a00,
                 acted: 0xd62728, object: 0x6fbf73};

// createRenderer() and orbitView() come from view3d.js, inlined before this script.

function line(points, colour) {
  const geometry = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
  return new THREE.Line(geometry, new THREE.LineBasicMaterial({color: colour}));
}

function sphere(p, radius, colour) {
  const mesh = new THREE.Mesh(new THREE.SphereBufferGeometry(radius, 16, 12), new THREE.MeshLambertMaterial({color: colour}));
  mesh.position.set(p[0], p[1], p[2]);
  return mesh;
}

// The object drawn as its bounding cylinder at a position of its frame's origin (its base is
// base_z above that).
function cylinder(p, colour, opacity) {
  const geometry = new THREE.CylinderBufferGeometry(DATA.object.radius, DATA.object.radius, DATA.object.height, 32);
  geometry.rotateX(Math.PI / 2);  // three.js cylinders stand along y; the world's up is z
  const material = new THREE.MeshLambertMaterial({color: colour, transparent: opacity < 1, opacity: opacity});
  const mesh = new THREE.Mesh(geometry, material);
  mesh.position.set(p[0], p[1], p[2] + DATA.object.base_z + DATA.object.height / 2);
  return mesh;
}

function drawViews() {
  const status = document.getElementById('webgl-status');
  const box = document.getElementById('view-box');
  const select = document.getElementById('view-select');
  if (DATA.views.length === 0) {
    status.textContent = 'No 3D views in this run';
    select.disabled = true;
    return;
  }
  DATA.views.forEach((view, i) => {
    const option = document.createElement('option');
    option.value = String(i);
    option.textContent = 'seed ' + view.seed + ', trial ' + view.trial + ' \u2014 ' + view.controller;
    select.appendChild(option);
  });
  const renderer = createRenderer();
  if (renderer === null) {
    status.textContent = 'WebGL is not available in this browser: the 3D view cannot be drawn (the tables above hold every figure)';
    status.classList.add('unavailable');
    select.disabled = true;
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  box.insertBefore(renderer.domElement, status);
  let scene = null;
  const orbit = {azimuth: -2.4, elevation: 0.6, distance: 0.6, center: new THREE.Vector3()};
  const {render} = orbitView(renderer, box, () => scene, orbit);

  function show(index) {
    const view = DATA.views[index];
    scene = new THREE.Scene();
    scene.background = new THREE.Color(COLOURS.background);
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.5);
    sun.position.set(0.6, -1.0, 1.4);
    scene.add(sun);
    if (view.object.length === 0) {
      status.textContent = 'This trial has no samples (' + view.controller + ')';
      render();
      return;
    }
    const first = view.object[0];
    const tableTop = first[2] + DATA.object.base_z;
    const table = new THREE.Mesh(new THREE.BoxBufferGeometry(0.4, 0.4, 0.01), new THREE.MeshLambertMaterial({color: COLOURS.table}));
    table.position.set(first[0], first[1], tableTop - 0.005);
    scene.add(table);
    scene.add(cylinder(first, COLOURS.object, 0.35));
    scene.add(cylinder(view.object[view.object.length - 1], COLOURS.object, 0.8));
    scene.add(line(view.hand, COLOURS.hand));
    scene.add(line(view.object, COLOURS.truth));
    scene.add(line(view.believed, COLOURS.believed));
    scene.add(sphere(view.believed[0], 0.004, COLOURS.believed));
    view.acted.forEach((c) => scene.add(sphere(c.p, 0.005, COLOURS.acted)));
    orbit.center.set(first[0], first[1], first[2]);
    render();
    const end = view.t.length ? view.t[view.t.length - 1].toFixed(2) : '0';
    status.textContent = '3D view: ' + view.controller + ' \u2014 ' + view.t.length + ' samples over ' + end +
                         ' s, ' + view.acted.length + ' contact(s) acted on; blue: hand (grasp point), green: object (true), ' +
                         'orange: object (believed), red: contacts acted on';
  }

  select.addEventListener('change', () => show(Number(select.value)));
  show(0);
}

drawViews();
