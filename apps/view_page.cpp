#include "apps/view_page.h"

#include <string_view>

namespace ipack::apps {

namespace {

// Error capture comes first, before the library, so that any script error of
// the page (or a shader that does not compile: three.js logs it with
// console.error) lands in data-ipack-errors, which tests read back.
constexpr std::string_view kPage = R"page(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>ipack view: @@TITLE@@</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; background: #eef0f3;
  font: 13px/1.4 system-ui, -apple-system, "Segoe UI", sans-serif; color: #1d2733; }
#view { position: absolute; inset: 0; }
#panel { position: absolute; top: 12px; left: 12px; width: 270px; max-height: calc(100% - 24px); overflow: auto;
  background: rgba(255,255,255,0.92); border-radius: 8px; box-shadow: 0 1px 6px rgba(0,0,0,0.18); padding: 10px 12px; }
#panel h1 { font-size: 14px; margin: 0 0 2px; word-break: break-all; }
#panel h2 { font-size: 12px; margin: 10px 0 4px; text-transform: uppercase; letter-spacing: 0.04em; color: #5a6673; }
#panel ul { margin: 0; padding-left: 0; list-style: none; }
#panel li { display: flex; justify-content: space-between; gap: 8px; }
#panel li span:first-child { overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
#panel li span:last-child { white-space: nowrap; }
.summary { color: #3b4654; }
.unplaced li { color: #a33a1e; }
.unplaced li.none { color: #2f7d32; }
label { display: block; margin-top: 4px; }
input[type=range] { width: 100%; }
.hint { margin-top: 8px; color: #6a7581; font-size: 11px; }
#picked { margin-top: 6px; min-height: 1.4em; color: #3b4654; }
#nowebgl { display: none; position: absolute; top: 45%; width: 100%; text-align: center; color: #a33a1e; }
</style>
<script>
(function () {
  var root = document.documentElement, errors = [];
  function note(message) {
    errors.push(String(message));
    root.setAttribute('data-ipack-errors', errors.join(' | '));
  }
  window.addEventListener('error', function (e) { note((e.message || 'script error') + ' (line ' + (e.lineno || 0) + ')'); });
  var consoleError = console.error;
  console.error = function () { note(Array.prototype.join.call(arguments, ' ')); consoleError.apply(console, arguments); };
  window.ipackNoteError = note;
})();
</script>
<script>@@THREE@@</script>
<script>@@ORBIT@@</script>
<script id="ipack-data" type="application/json">@@DATA@@</script>
</head>
<body>
<div id="view"></div>
<div id="nowebgl">WebGL is not available in this browser: the scene was built but cannot be drawn.</div>
<div id="panel">
  <h1 id="title"></h1>
  <div class="summary" id="summary"></div>
  <h2>Placed</h2><ul id="shapes"></ul>
  <h2>Not placed</h2><ul class="unplaced" id="unplaced"></ul>
  <h2>Show</h2>
  <label><input type="checkbox" id="show-container" checked> container shell</label>
  <label>cut above z = <span id="cut-value"></span><input type="range" id="cut" min="0" max="1000" value="1000"></label>
  <div id="picked"></div>
  <div class="hint">drag: turn &middot; right-drag or shift-drag: pan &middot; wheel: zoom &middot; click: item id</div>
</div>
<script>
(function () {
  'use strict';
  var root = document.documentElement;
  function report(key, value) { root.setAttribute('data-ipack-' + key, String(value)); }
  var data = JSON.parse(document.getElementById('ipack-data').textContent);

  function bytes(b64) {
    var s = atob(b64), out = new Uint8Array(s.length);
    for (var i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out.buffer;
  }
  // Flat shading: every triangle its own normal, as the certified mesh has.
  function geometry(mesh) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(bytes(mesh.positions)), 3));
    g.setIndex(new THREE.BufferAttribute(new Uint32Array(bytes(mesh.indices)), 1));
    var flat = g.toNonIndexed();
    flat.computeVertexNormals();
    return { indexed: g, flat: flat };
  }
  // Golden-angle hues, as ipack render's palette (apps/render_image.cpp): an
  // item has the same colour in both pictures.
  function colour(i) {
    var hue = ((i * 0.618033988749895) % 1) * 6, x = 1 - Math.abs((hue % 2) - 1);
    var c = [[1, x, 0], [x, 1, 0], [0, 1, x], [0, x, 1], [x, 0, 1], [1, 0, x]][Math.min(5, Math.floor(hue))];
    return new THREE.Color(0.35 + 0.6 * c[0], 0.35 + 0.6 * c[1], 0.35 + 0.6 * c[2]);
  }

  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef0f3);
  var container = geometry(data.container);
  container.indexed.computeBoundingBox();
  var box = container.indexed.boundingBox, centre = box.getCenter(new THREE.Vector3());
  var size = box.getSize(new THREE.Vector3()), radius = Math.max(size.length() / 2, 1e-9);

  var shell = new THREE.Group();
  shell.add(new THREE.Mesh(container.flat, new THREE.MeshPhongMaterial({
    color: 0x9fb3c8, transparent: true, opacity: 0.16, depthWrite: false, side: THREE.DoubleSide })));
  shell.add(new THREE.LineSegments(new THREE.EdgesGeometry(container.indexed, 25),
    new THREE.LineBasicMaterial({ color: 0x4d5d6e, transparent: true, opacity: 0.55 })));
  shell.renderOrder = 1;  // after the opaque items, so they show through it
  scene.add(shell);

  var cut = new THREE.Plane(new THREE.Vector3(0, 0, -1), box.max.z + radius);
  var drawn = 0, built = 0, meshes = [];
  data.shapes.forEach(function (shape) {
    var n = shape.ids.length;
    if (n === 0) return;
    var g = geometry(shape).flat, poses = new Float32Array(bytes(shape.poses)), colours = new Float32Array(3 * n);
    for (var k = 0; k < n; ++k) colour(shape.order[k]).toArray(colours, 3 * k);
    g.setAttribute('color', new THREE.InstancedBufferAttribute(colours, 3));
    var mesh = new THREE.InstancedMesh(g, new THREE.MeshPhongMaterial({
      vertexColors: THREE.VertexColors, shininess: 12, side: THREE.DoubleSide, clippingPlanes: [cut] }), n);
    var m = new THREE.Matrix4();
    for (var k = 0; k < n; ++k) {
      var p = poses.subarray(12 * k, 12 * k + 12);
      m.set(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], 0, 0, 0, 1);
      mesh.setMatrixAt(k, m);
    }
    mesh.instanceMatrix.needsUpdate = true;
    mesh.frustumCulled = false;  // the geometry's bounds are the rest pose's, not the instances'
    mesh.userData = { ids: shape.ids };
    mesh.onAfterRender = function () { drawn += n; };
    scene.add(mesh);
    meshes.push(mesh);
    built += n;
  });
  report('items', built);

  // The legend and the list of what was left out.
  document.getElementById('title').textContent = data.title;
  var placed = data.items, unplacedTotal = data.unplaced.reduce(function (s, u) { return s + u.count; }, 0);
  document.getElementById('summary').textContent = placed + ' of ' + (placed + unplacedTotal) + ' placed, coverage ' +
    (100 * data.coverage).toFixed(2) + ' %';
  function row(list, path, count) {
    var li = document.createElement('li'), a = document.createElement('span'), b = document.createElement('span');
    a.textContent = path.split(/[\\/]/).pop(); a.title = path; b.textContent = '\u00d7 ' + count; li.appendChild(a); li.appendChild(b); list.appendChild(li);
  }
  data.shapes.forEach(function (shape) { if (shape.ids.length) row(document.getElementById('shapes'), shape.name, shape.ids.length); });
  var unplacedList = document.getElementById('unplaced');
  data.unplaced.forEach(function (u) { row(unplacedList, u.mesh, u.count); });
  if (!data.unplaced.length) unplacedList.innerHTML = '<li class="none">every object was placed</li>';
  report('unplaced', unplacedTotal);

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true });
  } catch (e) {
    renderer = null;
  }
  if (!renderer || !renderer.getContext()) {
    report('webgl', 'unavailable');
    report('drawn', 0);
    document.getElementById('nowebgl').style.display = 'block';
    report('state', 'done');
    return;
  }
  report('webgl', 'ok');
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.localClippingEnabled = true;
  var view = document.getElementById('view'), panel = document.getElementById('panel');
  view.appendChild(renderer.domElement);

  var camera = new THREE.PerspectiveCamera(35, 1, radius / 100, radius * 100);
  camera.up.set(0, 0, 1);  // the container's z is up (rotation mode z, the print direction)
  camera.position.copy(centre).add(new THREE.Vector3(1.0, 1.6, 1.1).normalize().multiplyScalar(3.5 * radius));
  scene.add(camera);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667080, 0.55));
  var light = new THREE.DirectionalLight(0xffffff, 0.65);
  light.position.set(0.3, 0.6, 1);  // above-left of the viewer, follows the camera
  camera.add(light);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.screenSpacePanning = true;
  controls.update();

  function render() { renderer.render(scene, camera); }
  function resize() {
    var w = Math.max(view.clientWidth, 1), h = Math.max(view.clientHeight, 1);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    // Centre the scene in the room the panel leaves on a wide window.
    var shift = w > 2.5 * panel.offsetWidth ? (panel.offsetWidth + 12) / 2 : 0;
    camera.setViewOffset(w, h, -shift, 0, w, h);
    camera.updateProjectionMatrix();
    render();
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  document.getElementById('show-container').addEventListener('change', function (e) { shell.visible = e.target.checked; render(); });
  var slider = document.getElementById('cut'), cutValue = document.getElementById('cut-value');
  function setCut() {
    var f = slider.value / 1000, z = box.min.z + f * size.z;
    cut.constant = f >= 1 ? box.max.z + radius : z;
    cutValue.textContent = f >= 1 ? 'top (no cut)' : z.toPrecision(4);
    render();
  }
  slider.addEventListener('input', setCut);
  var raycaster = new THREE.Raycaster(), pointer = new THREE.Vector2(), down = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var r = renderer.domElement.getBoundingClientRect();
    pointer.set((e.clientX - r.left) / r.width * 2 - 1, -(e.clientY - r.top) / r.height * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    var hit = raycaster.intersectObjects(meshes).filter(function (h) { return cut.distanceToPoint(h.point) >= 0; })[0];
    document.getElementById('picked').textContent = hit ? 'item id ' + hit.object.userData.ids[hit.instanceId] : '';
  });

  // view.html#cut=0.5 opens cut at half the container's height (for links and screenshots).
  var asked = /cut=([0-9.]+)/.exec(window.location.hash);
  slider.value = asked ? Math.round(1000 * Math.min(1, Math.max(0, parseFloat(asked[1])))) : 1000;
  resize();
  setCut();
  drawn = 0;
  render();
  report('drawn', drawn);
  // Item pixels of the frame just drawn, on a 64 x 64 grid: a check that the
  // items reached the screen, not only their draw calls. Items are saturated
  // colours; the background, the shell and its edges are grey-blue.
  var gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, covered = 0;
  var px = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  for (var y = 0; y < 64; ++y)
    for (var x = 0; x < 64; ++x) {
      var k = 4 * (Math.floor((y + 0.5) * h / 64) * w + Math.floor((x + 0.5) * w / 64));
      if (Math.max(px[k], px[k + 1], px[k + 2]) - Math.min(px[k], px[k + 1], px[k + 2]) > 40) ++covered;
    }
  report('pixels', covered);
  report('state', 'done');
})();
</script>
</body>
</html>
)page";

}  // namespace

std::string fill_view_page(const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out;
  size_t from = 0;
  for (size_t at; (at = kPage.find("@@", from)) != std::string_view::npos;) {
    const size_t end = kPage.find("@@", at + 2);
    const std::string_view name = kPage.substr(at + 2, end - at - 2);
    out += kPage.substr(from, at - from);
    for (const auto& [key, text] : fields)
      if (key == name) out += text;
    from = end + 2;
  }
  out += kPage.substr(from);
  return out;
}

}  // namespace ipack::apps
