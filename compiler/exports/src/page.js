// The piece page's 3D views: the stitch mesh, its warps and darts from the #weave-data JSON with three.js, and the prediction's fabric.
(function () {
  'use strict';
  var status = document.getElementById('status');
  function report(state, text) {
    if (status.dataset.status === 'error') return;  // the first error stays
    status.dataset.status = state;
    status.textContent = text;
  }
  // Errors from here on; window.weaveErrors (set up in <head>) holds those met before.
  window.addEventListener('error', function (e) { report('error', 'error: ' + (e.message || 'could not load a resource')); }, true);
  // Anything refused by the page's Content-Security-Policy (a resource from outside) is an error too.
  document.addEventListener('securitypolicyviolation', function (e) { report('error', 'error: refused ' + e.blockedURI); });
  var consoleError = console.error;
  console.error = function () {
    report('error', 'error: ' + Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };

  // The colours the page draws with, from #weave-data's `colours` (the legend shows the same).
  var FULL, SHORT, INLAY, FIRST, DART, SEW, ARROW;
  function setColours(k) {
    FULL = [new THREE.Color(k.full), new THREE.Color(k.full_dark)];
    SHORT = [new THREE.Color(k.short), new THREE.Color(k.short_dark)];
    INLAY = new THREE.Color(k.inlay);
    FIRST = new THREE.Color(k.first_row);
    DART = k.dart_cut; SEW = k.dart_sew; ARROW = k.direction;
  }

  // The lights sum to 1 (ambient 0.4, directional 0.6 from the camera): a stitch face turned to
  // the viewer shows its row's colour as given, as the legend's swatch does. three.js r111 writes colours
  // linearly (no sRGB conversion), so the hex in is the hex out.
  function addLights(scene) {
    scene.add(new THREE.AmbientLight(0xffffff, 0.4));
    var light = new THREE.DirectionalLight(0xffffff, 0.6);
    scene.add(light);
    scene.add(light.target);
    return light;
  }

  // Places `camera` on the side `dir` (unit, from the model towards the viewer) with `up`, at the
  // distance where the farthest of `pts` (flat x, y, z) touches the view's border with 4 % to
  // spare, aimed at the middle of the model's extent on the screen. Exact for a perspective view.
  function frame(camera, pts, dir, up) {
    var right = new THREE.Vector3().crossVectors(up, dir).normalize();
    var u = new THREE.Vector3().crossVectors(dir, right);
    var n = pts.length / 3, i, x, y, z;
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (i = 0; i < n; ++i) {
      x = pts[3 * i] * right.x + pts[3 * i + 1] * right.y + pts[3 * i + 2] * right.z;
      y = pts[3 * i] * u.x + pts[3 * i + 1] * u.y + pts[3 * i + 2] * u.z;
      z = pts[3 * i] * dir.x + pts[3 * i + 1] * dir.y + pts[3 * i + 2] * dir.z;
      lo = [Math.min(lo[0], x), Math.min(lo[1], y), Math.min(lo[2], z)];
      hi = [Math.max(hi[0], x), Math.max(hi[1], y), Math.max(hi[2], z)];
    }
    var c = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    var tanV = Math.tan(camera.fov * Math.PI / 360) * 0.96, tanH = tanV * camera.aspect;
    // The distance for the aim c, then the aim moved to the middle of the model's extent as the
    // perspective view shows it (nearer points look larger), a few times: it settles quickly.
    var d = 1e-3;
    for (var round = 0; round < 4; ++round) {
      d = 1e-3;
      var ax = [Infinity, -Infinity], ay = [Infinity, -Infinity];
      for (i = 0; i < n; ++i) {
        x = pts[3 * i] * right.x + pts[3 * i + 1] * right.y + pts[3 * i + 2] * right.z - c[0];
        y = pts[3 * i] * u.x + pts[3 * i + 1] * u.y + pts[3 * i + 2] * u.z - c[1];
        z = pts[3 * i] * dir.x + pts[3 * i + 1] * dir.y + pts[3 * i + 2] * dir.z - c[2];
        d = Math.max(d, z + Math.abs(x) / tanH, z + Math.abs(y) / tanV);
      }
      if (round === 3) break;  // the distance for the last aim
      for (i = 0; i < n; ++i) {
        x = pts[3 * i] * right.x + pts[3 * i + 1] * right.y + pts[3 * i + 2] * right.z - c[0];
        y = pts[3 * i] * u.x + pts[3 * i + 1] * u.y + pts[3 * i + 2] * u.z - c[1];
        z = d - (pts[3 * i] * dir.x + pts[3 * i + 1] * dir.y + pts[3 * i + 2] * dir.z - c[2]);
        ax = [Math.min(ax[0], x / z), Math.max(ax[1], x / z)];
        ay = [Math.min(ay[0], y / z), Math.max(ay[1], y / z)];
      }
      c[0] += (ax[0] + ax[1]) / 2 * d;
      c[1] += (ay[0] + ay[1]) / 2 * d;
    }
    var target = right.clone().multiplyScalar(c[0]).add(u.clone().multiplyScalar(c[1])).add(dir.clone().multiplyScalar(c[2]));
    camera.up.copy(u);
    camera.position.copy(target).add(dir.clone().multiplyScalar(d));
    camera.near = d / 200;
    camera.far = d * 20;
    camera.updateProjectionMatrix();
    camera.lookAt(target);
    return target;
  }

  // A view: a renderer on `canvas`, its scene, camera, controls and light.
  function View(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
    this.renderer.setClearColor(0x20242b);
    this.scene = new THREE.Scene();
    this.light = addLights(this.scene);
    this.camera = new THREE.PerspectiveCamera(40, canvas.clientWidth / canvas.clientHeight, 0.1, 1000);
  }
  View.prototype.start = function (target) {
    var self = this;
    this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(target);
    this.controls.update();
    this.render = function () {
      self.light.position.copy(self.camera.position);
      self.light.target.position.copy(self.controls.target);
      self.light.target.updateMatrixWorld();
      self.renderer.render(self.scene, self.camera);
    };
    this.controls.addEventListener('change', function () { self.render(); });
    this.render();
  };
  // Client (CSS px) coordinates of a world point.
  View.prototype.project = function (p) {
    var v = new THREE.Vector3(p[0], p[1], p[2]).project(this.camera);
    var rect = this.canvas.getBoundingClientRect();
    return [rect.left + (v.x + 1) / 2 * rect.width, rect.top + (1 - v.y) / 2 * rect.height];
  };
  // The drawn colour [r, g, b] (0-255) at client coordinates.
  View.prototype.pixel = function (cx, cy) {
    var rect = this.canvas.getBoundingClientRect();
    var gl = this.renderer.getContext(), px = new Uint8Array(4);
    var x = Math.floor((cx - rect.left) * this.canvas.width / rect.width);
    var y = this.canvas.height - 1 - Math.floor((cy - rect.top) * this.canvas.height / rect.height);
    gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return [px[0], px[1], px[2]];
  };

  // The strain scale of the prediction's views and strain.png: blue 0 %, white at half of `top`, red at `top` % and above.
  function strainColour(s, scale) {
    var t = Math.max(0, Math.min(1, s / scale.top_pct));
    return t < 0.5 ? new THREE.Color(scale.low).lerp(new THREE.Color(scale.mid), 2 * t)
                   : new THREE.Color(scale.mid).lerp(new THREE.Color(scale.high), 2 * t - 1);
  }

  // The fabric the prediction laid on the form (quads of node ids), coloured by node strain.
  function fabricView(canvas, f, top) {
    var view = new View(canvas);
    var nq = f.quads.length / 4, P = new Float32Array(nq * 18), C = new Float32Array(nq * 18), k = 0;
    for (var q = 0; q < nq; ++q)
      [0, 1, 2, 0, 2, 3].forEach(function (i) {
        var v = f.quads[4 * q + i], c = strainColour(f.strain[v], top);
        P.set([f.positions[3 * v], f.positions[3 * v + 1], f.positions[3 * v + 2]], 3 * k);
        C.set([c.r, c.g, c.b], 3 * k);
        ++k;
      });
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(P, 3));
    g.setAttribute('color', new THREE.BufferAttribute(C, 3));
    g.computeVertexNormals();
    view.scene.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide })));
    return view;
  }

  try {
    var data = JSON.parse(document.getElementById('weave-data').textContent);
    setColours(data.colours);
    var canvas = document.getElementById('viewport');
    var main = new View(canvas);
    var scene = main.scene, camera = main.camera;

    var pos = data.positions;
    var nv = pos.length / 3;
    var warpOf = data.vertex_warp || [];
    var shortest = Math.max(0.05, Math.max.apply(null, data.short));  // the warmest colour goes to the shortest row
    function vertex(v) { return new THREE.Vector3(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]); }
    function rowColour(pick) {
      if (pick === firstRow) return FIRST;
      if (data.inlay[pick - 1]) return INLAY;
      var t = Math.min(1, data.short[pick - 1] / shortest);
      return FULL[pick % 2].clone().lerp(SHORT[pick % 2], t);
    }

    // The stitches, unindexed so that every face keeps its row's colour; per vertex the sum of
    // its faces' normals (for the darts' stitches across the cut).
    var nt = data.tri_pick.length;
    var P = new Float32Array(nt * 9), C = new Float32Array(nt * 9), vn = new Float32Array(pos.length);
    var normal = new THREE.Vector3(), e1 = new THREE.Vector3(), e2 = new THREE.Vector3(), fn = new THREE.Vector3();
    var first = new THREE.Vector3(), firstN = 0, firstRow = Infinity;
    for (var t = 0; t < nt; ++t) firstRow = Math.min(firstRow, data.tri_pick[t]);
    for (var t = 0; t < nt; ++t) {
      var c = rowColour(data.tri_pick[t]);
      var a = vertex(data.tris[3 * t]), b = vertex(data.tris[3 * t + 1]), d = vertex(data.tris[3 * t + 2]);
      e1.subVectors(b, a); e2.subVectors(d, a); fn.crossVectors(e1, e2); normal.add(fn);
      [a, b, d].forEach(function (p, k) {
        P.set([p.x, p.y, p.z], 9 * t + 3 * k);
        C.set([c.r, c.g, c.b], 9 * t + 3 * k);
        var v = data.tris[3 * t + k];
        vn[3 * v] += fn.x; vn[3 * v + 1] += fn.y; vn[3 * v + 2] += fn.z;
      });
      if (data.tri_pick[t] === firstRow) { first.add(a).add(b).add(d); firstN += 3; }
    }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(P, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(C, 3));
    geometry.computeVertexNormals();
    var stitches = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
      vertexColors: THREE.VertexColors, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
    scene.add(stitches);

    var sphere = new THREE.Box3().setFromArray(pos).getBoundingSphere(new THREE.Sphere());
    var r = Math.max(sphere.radius, 1);

    // The warps in their materials' colours; stiff ones (fibres, wires) as tubes so that they stand out.
    // (The steel of a chart's edge was drawn light blue: its tube was lit with a blue emissive glow
    // added and lights summing to 1.15.)
    var fibres = 0;
    data.warp_lines.forEach(function (line) {
      var name = data.warp_material[line.warp - 1];
      var m = data.materials[name] || { color: '#c8c8c8', stiff: false };
      var pts = line.v.map(vertex);
      if (pts.length < 2) return;
      if (m.stiff) {
        ++fibres;
        var tube = new THREE.TubeGeometry(new THREE.CatmullRomCurve3(pts), Math.min(4 * pts.length, 2000), 0.6, 8, false);
        // Unlit like the thin warps: drawn in the material's colour from every side, as its legend
        // swatch shows it (a lit tube seen along its length is darker than its colour).
        var mesh = new THREE.Mesh(tube, new THREE.MeshBasicMaterial({ color: m.color }));
        mesh.name = 'stiff-warp';
        scene.add(mesh);
      } else {
        var g = new THREE.BufferGeometry().setFromPoints(pts);
        scene.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: m.color })));
      }
    });

    // Darts: the cut from its interior end to the boundary, along the stitch mesh (each sample of
    // the straight segment moved to the nearest vertex), and marks across it where the warps cross it
    // (sewn where its lips meet, floated where the form puts them apart: docs/knitmap.md).
    function nearest(p) {
      var best = 0, bd = Infinity;
      for (var v = 0; v < nv; ++v) {
        var dx = pos[3 * v] - p.x, dy = pos[3 * v + 1] - p.y, dz = pos[3 * v + 2] - p.z, dd = dx * dx + dy * dy + dz * dz;
        if (dd < bd) { bd = dd; best = v; }
      }
      return best;
    }
    var darts = 0, tick = Math.max(0.8, r / 50);
    (data.darts || []).forEach(function (dart) {
      var from = new THREE.Vector3().fromArray(dart.from), to = new THREE.Vector3().fromArray(dart.to);
      var n = Math.min(64, Math.max(2, Math.ceil(from.distanceTo(to) / tick)));
      var ids = [];
      for (var i = 0; i <= n; ++i) {
        var v = nearest(from.clone().lerp(to, i / n));
        if (!ids.length || ids[ids.length - 1] !== v) ids.push(v);
      }
      if (ids.length < 2) return;
      // Drawn over the surface (no depth test): a dart behind a fold still shows where it is.
      var cut = new THREE.Line(new THREE.BufferGeometry().setFromPoints(ids.map(vertex)),
                               new THREE.LineBasicMaterial({ color: DART, depthTest: false }));
      cut.name = 'dart-cut';
      cut.renderOrder = 9;
      scene.add(cut);
      var sew = [];
      for (var k = 0; k < ids.length; ++k) {
        var along = vertex(ids[Math.min(k + 1, ids.length - 1)]).sub(vertex(ids[Math.max(k - 1, 0)]));
        var across = along.cross(new THREE.Vector3(vn[3 * ids[k]], vn[3 * ids[k] + 1], vn[3 * ids[k] + 2]));
        if (across.lengthSq() < 1e-18) continue;
        across.setLength(tick);
        var p = vertex(ids[k]);
        sew.push(p.clone().add(across), p.clone().sub(across));
      }
      var stitchesAcross = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(sew),
                                                  new THREE.LineBasicMaterial({ color: SEW, depthTest: false }));
      stitchesAcross.name = 'dart-sew';
      stitchesAcross.renderOrder = 9;
      scene.add(stitchesAcross);
      ++darts;
    });

    // Look at the piece from its outside (the mean face normal), warps running up the screen.
    if (normal.lengthSq() < 1e-12) normal.set(0, 0, 1);
    normal.normalize();
    var up = new THREE.Vector3();
    data.warp_lines.forEach(function (line) {
      if (line.v.length > 1) up.add(vertex(line.v[line.v.length - 1]).sub(vertex(line.v[0])));
    });
    up.sub(normal.clone().multiplyScalar(up.dot(normal)));
    if (up.lengthSq() < 1e-12) up.set(0, 1, 0).sub(normal.clone().multiplyScalar(normal.y));
    if (up.lengthSq() < 1e-12) up.set(1, 0, 0);
    up.normalize();

    // The first row woven (W-code row 1, or 2 after a set-up row without stitches) and the weaving
    // direction: an arrow from it along the warps, the way the rows follow each other.
    if (firstN) {
      first.divideScalar(firstN);
      var arrow = new THREE.ArrowHelper(up, first, Math.max(4, 0.35 * r), ARROW, Math.max(1.5, 0.08 * r), Math.max(1, 0.05 * r));
      arrow.name = 'weaving-direction';
      arrow.line.material.depthTest = false;
      arrow.cone.material.depthTest = false;
      arrow.renderOrder = 10;
      scene.add(arrow);
    }

    // Seen from a little below and beside the outside, framed to fill the view; or where the
    // reader left the camera on this piece's page (kept for the tab's session: a page that
    // `weave watch --serve` reloads after each compile keeps its view).
    var side = new THREE.Vector3().crossVectors(up, normal);
    var dir = normal.clone().multiplyScalar(2.4).add(up.clone().multiplyScalar(-2.1)).add(side.multiplyScalar(0.75)).normalize();
    var viewUp = new THREE.Vector3().crossVectors(dir, new THREE.Vector3().crossVectors(up, dir)).normalize();
    var target = frame(camera, pos, dir, viewUp);
    var key = 'weave.camera:' + data.piece;
    var restored = false;
    try {
      var saved = JSON.parse(window.sessionStorage.getItem(key) || 'null');
      var ok = function (a) { return Array.isArray(a) && a.length === 3 && a.every(isFinite); };
      if (saved && ok(saved.position) && ok(saved.target) && ok(saved.up)) {
        camera.position.fromArray(saved.position);
        camera.up.fromArray(saved.up);
        target.fromArray(saved.target);
        camera.lookAt(target);
        restored = true;
      }
    } catch (e) { /* no session storage (a sandboxed frame): the framed view */ }
    main.start(target);
    main.controls.addEventListener('change', function () {
      try {
        window.sessionStorage.setItem(key, JSON.stringify({ position: camera.position.toArray(), target: main.controls.target.toArray(),
                                                            up: camera.up.toArray() }));
      } catch (e) { /* not kept */ }
    });

    // Hover: the row (W-code row = pick) and the warp of the stitch under the pointer, 1-based.
    var raycaster = new THREE.Raycaster();
    var hover = document.getElementById('hover');
    var releasesAt = {};  // "pick,warp" -> stitch heights, for a row that repeats C
    (data.releases || []).forEach(function (r) { releasesAt[r[0] + ',' + r[1]] = r[2]; });
    main.stitchAt = function (cx, cy) {
      var rect = canvas.getBoundingClientRect();
      var m = new THREE.Vector2((cx - rect.left) / rect.width * 2 - 1, 1 - (cy - rect.top) / rect.height * 2);
      raycaster.setFromCamera(m, camera);
      var hit = raycaster.intersectObject(stitches)[0];
      if (!hit) return null;
      var t = hit.faceIndex, warp = 0, bd = Infinity;
      for (var k = 0; k < 3; ++k) {
        var v = data.tris[3 * t + k], dd = vertex(v).distanceToSquared(hit.point);
        if (warpOf[v] > 0 && dd < bd) { bd = dd; warp = warpOf[v]; }
      }
      return { row: data.tri_pick[t], warp: warp };
    };
    canvas.addEventListener('mousemove', function (e) {
      var s = main.stitchAt(e.clientX, e.clientY);
      if (!s) { hover.hidden = true; return; }
      var k = data.releases && s.warp ? releasesAt[s.row + ',' + s.warp] : 0;
      hover.textContent = 'row ' + s.row + (s.warp ? ', warp ' + s.warp : '') + (k > 1 ? ', releases ' + k + ' s_h' : '');
      var rect = canvas.getBoundingClientRect();
      hover.style.left = (e.clientX - rect.left + 14) + 'px';
      hover.style.top = (e.clientY - rect.top + 10) + 'px';
      hover.hidden = false;
    });
    canvas.addEventListener('mouseleave', function () { hover.hidden = true; });
    window.weaveView = main;

    // The prediction's views: the fabric on the form, and the same piece woven flat, each framed
    // the way the main view first was.
    var views = [];
    if (data.prediction) {
      [['predicted-view', data.prediction.woven], ['flat-view', data.prediction.flat]].forEach(function (p) {
        var el = document.getElementById(p[0]);
        if (!el || !p[1]) return;
        var v = fabricView(el, p[1], data.prediction.scale);
        v.start(frame(v.camera, p[1].positions, dir, viewUp));
        views.push(v);
      });
      window.weavePrediction = views;
    }

    var rect = canvas.getBoundingClientRect();
    status.dataset.viewport = [Math.round(rect.left + window.scrollX), Math.round(rect.top + window.scrollY),
                               Math.round(rect.width), Math.round(rect.height)].join(',');
    status.dataset.darts = String(darts);
    status.dataset.camera = restored ? 'restored' : 'framed';
    if (window.weaveErrors && window.weaveErrors.length) report('error', 'error: ' + window.weaveErrors.join('; '));
    report('ok', nt + ' triangles of ' + data.picks + ' picks drawn' + (fibres ? ', ' + fibres + ' stiff warps' : '') +
           (darts ? ', ' + darts + ' darts' : '') + (views.length ? ', ' + views.length + ' prediction views' : '') +
           (data.surface ? ' (on the surface)' : ' (laid flat)'));
  } catch (err) {
    report('error', 'error: ' + (err && err.message ? err.message : String(err)));
    if (window.console) console.error(err);
  }
})();
