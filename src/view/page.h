// The viewer page: HTML, CSS and the script that draws the data (view/viewer.h). writeViewer
// replaces @@TITLE@@, @@THREE@@ (three.min.js), @@ORBIT@@ (OrbitControls.js) and @@DATA@@ (the
// JSON of viewerData). Classic scripts, not modules: browsers load modules from file:// only
// through a server.
#pragma once

namespace ompl_ddp::view::page {

constexpr const char* kPage = R"PAGE(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>@@TITLE@@</title>
<style>
body { margin: 0; font: 13px sans-serif; overflow: hidden; background: #f4f6f9; }
#panel { position: absolute; top: 8px; left: 8px; background: rgba(255,255,255,0.92); padding: 8px 10px;
         max-height: 80vh; overflow: auto; border-radius: 4px; box-shadow: 0 1px 3px rgba(0,0,0,0.2); }
#panel label { display: block; white-space: nowrap; }
#panel .head { font-weight: bold; margin-top: 6px; }
#time { position: absolute; bottom: 10px; left: 8px; right: 8px; display: none; background: rgba(255,255,255,0.92);
        padding: 6px 10px; border-radius: 4px; }
#slider { width: 70%; vertical-align: middle; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 4px; border-radius: 2px; }
</style></head>
<body>
<div id="panel"><div id="title" class="head"></div><div id="toggles"></div>
  <label><input type="checkbox" id="frames" checked> hand frames along paths</label>
  <div style="color:#666;margin-top:6px">drag: orbit · wheel: zoom · right drag: pan</div></div>
<div id="time"><button id="play">play</button> <input type="range" id="slider" min="0" max="0" value="0">
  <span id="clock"></span></div>
<script>
window.viewerErrors = [];
window.addEventListener('error', function (e) {
  window.viewerErrors.push(String(e.message));
  document.body.setAttribute('data-errors', String(window.viewerErrors.length));
});
</script>
<script>@@THREE@@</script>
<script>@@ORBIT@@</script>
<script id="data" type="application/json">@@DATA@@</script>
<script>
(function () {
  var data = JSON.parse(document.getElementById('data').textContent);
  var W = data.scene.workspace;
  var lo = new THREE.Vector3().fromArray(W.min), hi = new THREE.Vector3().fromArray(W.max);
  var centre = lo.clone().add(hi).multiplyScalar(0.5), size = hi.clone().sub(lo), reach = size.length();
  document.getElementById('title').textContent = 'scene ' + data.scene.name;

  var renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.setClearColor(0xf4f6f9);
  document.body.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.005, 50);
  camera.up.set(0, 0, 1);  // z up: the robot's base frame
  camera.position.set(centre.x + 1.7 * reach, centre.y - 1.3 * reach, centre.z + 0.9 * reach);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  scene.add(new THREE.AmbientLight(0xffffff, 0.65));
  var sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(1, -1.5, 2);
  scene.add(sun);

  var toggles = document.getElementById('toggles');
  function heading(text) {
    var d = document.createElement('div'); d.className = 'head'; d.textContent = text; toggles.appendChild(d);
  }
  function group(name, colour, on) {
    var g = new THREE.Group(); g.visible = on; scene.add(g);
    var label = document.createElement('label'), box = document.createElement('input');
    box.type = 'checkbox'; box.checked = on;
    box.addEventListener('change', function () { g.visible = box.checked; });
    var swatch = document.createElement('span'); swatch.className = 'swatch';
    swatch.style.background = '#' + new THREE.Color(colour).getHexString();
    label.appendChild(box); label.appendChild(document.createTextNode(' ')); label.appendChild(swatch);
    label.appendChild(document.createTextNode(name)); toggles.appendChild(label);
    return g;
  }
  var frameGroups = [];
  document.getElementById('frames').addEventListener('change', function (e) {
    frameGroups.forEach(function (g) { g.visible = e.target.checked; });
  });
  function line(points, colour, opacity) {
    var flat = [];
    points.forEach(function (p) { flat.push(p[0], p[1], p[2]); });
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
    return new THREE.Line(geometry, new THREE.LineBasicMaterial({color: colour, transparent: opacity < 1, opacity: opacity}));
  }
  // Small frames (x red, y green, z blue) of the hand's orientation at about 12 poses of a path.
  function frames(points, parent) {
    if (points[0].length < 7) return;
    var g = new THREE.Group(), step = Math.max(1, Math.floor(points.length / 12)), l = 0.04 * reach;
    var flat = [], colours = [];
    var axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]], tint = [[0.9, 0.1, 0.1], [0.1, 0.7, 0.1], [0.1, 0.2, 0.9]];
    for (var i = 0; i < points.length; i += step) {
      var p = points[i], q = new THREE.Quaternion(p[3], p[4], p[5], p[6]).normalize();
      for (var a = 0; a < 3; ++a) {
        var e = new THREE.Vector3().fromArray(axes[a]).applyQuaternion(q).multiplyScalar(l);
        flat.push(p[0], p[1], p[2], p[0] + e.x, p[1] + e.y, p[2] + e.z);
        colours.push.apply(colours, tint[a].concat(tint[a]));
      }
    }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
    g.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({vertexColors: THREE.VertexColors})));
    g.visible = document.getElementById('frames').checked;
    frameGroups.push(g);
    parent.add(g);
  }

  // The workspace and the obstacles.
  heading('scene');
  var ws = group('workspace', 0x555555, true);
  var wsBox = new THREE.BoxBufferGeometry(size.x, size.y, size.z);
  var edges = new THREE.LineSegments(new THREE.EdgesGeometry(wsBox), new THREE.LineBasicMaterial({color: 0x555555}));
  edges.position.copy(centre); ws.add(edges);
  var obstacleGroup = group('obstacles (' + data.scene.obstacles.length + ')', 0xf08c26, true);
  var solid = new THREE.MeshLambertMaterial({color: 0xf08c26, transparent: true, opacity: 0.55, side: THREE.DoubleSide});
  data.scene.obstacles.forEach(function (o) {
    if (o.type === 'box') {
      var m = new THREE.Mesh(new THREE.BoxBufferGeometry(o.max[0] - o.min[0], o.max[1] - o.min[1], o.max[2] - o.min[2]), solid);
      m.position.set((o.min[0] + o.max[0]) / 2, (o.min[1] + o.max[1]) / 2, (o.min[2] + o.max[2]) / 2);
      obstacleGroup.add(m);
    } else if (o.type === 'sphere') {
      var s = new THREE.Mesh(new THREE.SphereBufferGeometry(o.radius, 24, 16), solid);
      s.position.fromArray(o.center); obstacleGroup.add(s);
    } else if (o.type === 'mesh') {
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(o.vertices, 3));
      g.setIndex(o.triangles); g.computeVertexNormals();
      obstacleGroup.add(new THREE.Mesh(g, solid));
    } else if (o.type === 'cells') {
      var n = o.cells.length / 6, unit = new THREE.BoxBufferGeometry(1, 1, 1);
      var cells = new THREE.InstancedMesh(unit, solid, n), matrix = new THREE.Matrix4();
      for (var i = 0; i < n; ++i) {
        var c = o.cells.slice(6 * i, 6 * i + 6);
        matrix.makeScale(c[3] - c[0], c[4] - c[1], c[5] - c[2]);
        matrix.setPosition((c[0] + c[3]) / 2, (c[1] + c[4]) / 2, (c[2] + c[5]) / 2);
        cells.setMatrixAt(i, matrix);
      }
      obstacleGroup.add(cells);
    }
  });

  var paths = 0;
  if (data.plans.length) heading('ddp plan');
  data.plans.forEach(function (p) {
    var valid = p.samples.filter(function (s) { return s.valid; }).length;
    var chosen = group(p.label + ' (' + p.strategy + ', ' + (p.valid ? 'valid' : 'invalid') + ')', 0x1f4fbf, true);
    chosen.add(line(p.path, 0x1f4fbf, 1)); frames(p.path, chosen); ++paths;
    var good = group('  samples valid (' + valid + ')', 0x2ca02c, true);
    var badSamples = group('  samples invalid (' + (p.samples.length - valid) + ')', 0xd62728, true);
    p.samples.forEach(function (s) {
      (s.valid ? good : badSamples).add(line(s.path, s.valid ? 0x2ca02c : 0xd62728, 0.55)); ++paths;
    });
  });

  if (data.bench.length) heading('ddp bench (solved runs)');
  var palette = [0x8c564b, 0x17becf, 0xbcbd22, 0xe377c2, 0x7f7f7f, 0x9467bd];
  data.bench.forEach(function (b, k) {
    var colour = palette[k % palette.length];
    var g = group(b.label + ' (' + b.paths.length + ')', colour, true);
    b.paths.forEach(function (p) { g.add(line(p, colour, 0.9)); frames(p, g); ++paths; });
  });

  if (data.sets.length) heading('ddp report (sampled paths of its cells)');
  data.sets.forEach(function (s) {
    var valid = s.paths.filter(function (p) { return p.valid; }).length;
    var g = group(s.label + ' (' + valid + '/' + s.paths.length + ' valid)', 0x2ca02c, s.shown);
    s.paths.forEach(function (p) { g.add(line(p.path, p.valid ? 0x2ca02c : 0xd62728, 0.55)); ++paths; });
  });

  if (data.runs.length) heading('ddp run');
  var arms = [], longest = null;
  data.runs.forEach(function (r) {
    var g = group(r.label + ' (' + r.planner + ', ' + (r.reached ? 'reached' : 'not reached') + ')', 0x7b3fa0, true);
    g.add(line(r.executed, 0x7b3fa0, 1)); frames(r.executed, g); ++paths;
    r.contacts.forEach(function (c) {
      var dot = new THREE.Mesh(new THREE.SphereBufferGeometry(0.006, 10, 8), new THREE.MeshBasicMaterial({color: 0xd62728}));
      dot.position.set(c[0], c[1], c[2]); g.add(dot);
    });
    if (r.frames) {
      var armGroup = group('  arm', 0x333333, true);
      var geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(r.frames.arm[0], 3));
      var arm = new THREE.Line(geometry, new THREE.LineBasicMaterial({color: 0x333333}));
      armGroup.add(arm);
      arms.push({frames: r.frames, line: arm});
      if (!longest || r.frames.t.length > longest.t.length) longest = r.frames;
    }
  });

  // The time slider: every run's arm at the same simulated time.
  var slider = document.getElementById('slider'), clock = document.getElementById('clock');
  var playing = false, simTime = 0, last = null, end = longest ? longest.t[longest.t.length - 1] : 0;
  function showTime(t) {
    simTime = t;
    arms.forEach(function (a) {
      var ts = a.frames.t, i = 0;
      while (i + 1 < ts.length && ts[i + 1] <= t) ++i;
      a.line.geometry.attributes.position.array.set(a.frames.arm[i]);
      a.line.geometry.attributes.position.needsUpdate = true;
    });
    clock.textContent = t.toFixed(2) + ' s of ' + end.toFixed(2) + ' s';
  }
  if (longest) {
    document.getElementById('time').style.display = 'block';
    slider.max = String(longest.t.length - 1);
    slider.addEventListener('input', function () { showTime(longest.t[Number(slider.value)]); });
    document.getElementById('play').addEventListener('click', function () {
      playing = !playing; last = null;
      this.textContent = playing ? 'pause' : 'play';
      if (playing && simTime >= end) simTime = 0;
    });
    showTime(0);
  }

  window.addEventListener('resize', function () {
    camera.aspect = window.innerWidth / window.innerHeight; camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
  });
  function frame(now) {
    if (playing && longest) {
      if (last !== null) showTime(Math.min(end, simTime + (now - last) / 1000));
      last = now;
      var i = 0;
      while (i + 1 < longest.t.length && longest.t[i + 1] <= simTime) ++i;
      slider.value = String(i);
      if (simTime >= end) { playing = false; document.getElementById('play').textContent = 'play'; }
    }
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  // The first frame is drawn before the script ends, so the page says it has drawn before its
  // load event. ms: from the start of the page's navigation to that first frame.
  renderer.render(scene, camera);
  document.body.setAttribute('data-ready', JSON.stringify({obstacles: data.scene.obstacles.length, paths: paths,
                                                           runs: data.runs.length, ms: Math.round(performance.now())}));
  requestAnimationFrame(frame);
})();
</script>
</body></html>
)PAGE";

}  // namespace ompl_ddp::view::page
