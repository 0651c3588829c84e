// The reports' 3D views share this: a WebGL renderer when the browser has one, and a camera
// orbiting a centre with the world's z up (drag to orbit, wheel to zoom).
'use strict';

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

// The camera of `renderer` (already in `box`) orbiting `orbit.center`; `scene()` gives what to
// draw. Returns {camera, orbit, render}; the listeners redraw on drag, wheel and resize.
function orbitView(renderer, box, scene, orbit) {
  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
  camera.up.set(0, 0, 1);  // z up, as the robot's world frame
  function render() {
    renderer.setSize(box.clientWidth, box.clientHeight);
    camera.aspect = box.clientWidth / box.clientHeight;
    const ce = Math.cos(orbit.elevation);
    camera.position.set(orbit.center.x + orbit.distance * ce * Math.cos(orbit.azimuth),
                        orbit.center.y + orbit.distance * ce * Math.sin(orbit.azimuth),
                        orbit.center.z + orbit.distance * Math.sin(orbit.elevation));
    camera.near = orbit.distance / 100;
    camera.far = orbit.distance * 10;
    camera.updateProjectionMatrix();
    camera.lookAt(orbit.center);
    renderer.render(scene(), camera);
  }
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
  return {camera: camera, orbit: orbit, render: render};
}
