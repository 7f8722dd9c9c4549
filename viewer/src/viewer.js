// The interactive viewer of `lidarclust view`: one WebGL scene of the scan (one BufferGeometry of
// typed arrays, one draw call for the points), cluster boxes and centre lines, a cluster table
// that flies the camera to a cluster and highlights it, and a tooltip on hover. Needs the global
// THREE (the bundle of viewer/src/three_entry.js) and the JSON in #lidarclust-data.
(() => {
  'use strict';
  const data = JSON.parse(document.getElementById('lidarclust-data').textContent);
  const state = { ready: false, selected: -1, animating: false, hovered: -1, frames: 0 };

  function decode(base64, Type) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  const positions = decode(data.positions, Float32Array);
  const labels = decode(data.labels, Int32Array);
  const colorModes = {};
  for (const [name, base64] of Object.entries(data.colors)) colorModes[name] = decode(base64, Uint8Array);
  const clusters = data.clusters;
  const count = labels.length;

  // Renderer, camera (sensor frame: x forward, y left, z up) and orbit controls.
  const canvas = document.getElementById('canvas');
  // No multisampling: in headless Chromium's software renderer (SwiftShader) it tripled the frame
  // time of the 122k-point sample (about 80 ms against 210-360 ms at 1060 x 800); points are
  // square sprites anyway.
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x0e0f14, 1);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(55, 1, 0.1, 2000);
  camera.up.set(0, 0, 1);
  camera.position.set(-22, -16, 24);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.target.set(10, 0, -1.5);
  controls.update();

  // The points: position, colour (normalised bytes) and label per point, one draw call.
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  const rgb = new Uint8Array(count * 3);
  rgb.set(colorModes.cluster);
  const rgbAttribute = new THREE.BufferAttribute(rgb, 3, true);
  geometry.setAttribute('rgb', rgbAttribute);
  geometry.setAttribute('label', new THREE.BufferAttribute(Float32Array.from(labels), 1));
  geometry.computeBoundingSphere();
  const uniforms = {
    size: { value: 0.08 }, scale: { value: 500 }, selected: { value: -1 },
    showGround: { value: 1 }, showUnassigned: { value: 1 },
  };
  const material = new THREE.ShaderMaterial({
    uniforms,
    vertexShader: `
      attribute vec3 rgb;
      attribute float label;
      uniform float size, scale, selected, showGround, showUnassigned;
      varying vec3 vColor;
      void main() {
        vec4 mv = modelViewMatrix * vec4(position, 1.0);
        bool hidden = (label < -1.5 && showGround < 0.5) ||
                      (label > -1.5 && label < -0.5 && showUnassigned < 0.5);
        bool chosen = selected >= 0.0 && abs(label - selected) < 0.5;
        float s = clamp(size * scale / max(-mv.z, 0.01), 1.0, 10.0);
        gl_PointSize = hidden ? 0.0 : (chosen ? max(2.0 * s, 4.0) : s);
        gl_Position = hidden ? vec4(2.0, 2.0, 2.0, 1.0) : projectionMatrix * mv;
        vColor = chosen ? mix(rgb, vec3(1.0), 0.3) : (selected >= 0.0 ? rgb * 0.35 : rgb);
      }`,
    fragmentShader: `
      varying vec3 vColor;
      void main() { gl_FragColor = vec4(vColor, 1.0); }`,
  });
  scene.add(new THREE.Points(geometry, material));

  // Boxes and centre lines: one LineSegments each, per-vertex colours.
  function boxCorners(c, oriented) {
    const out = [];
    for (let k = 0; k < 8; ++k) {
      if (oriented) {
        const cy = Math.cos(c.obb.yaw_rad), sy = Math.sin(c.obb.yaw_rad);
        const l = ((k & 1) ? 0.5 : -0.5) * c.obb.size_m[0];
        const w = ((k & 2) ? 0.5 : -0.5) * c.obb.size_m[1];
        const h = ((k & 4) ? 0.5 : -0.5) * c.obb.size_m[2];
        out.push([c.obb.center_m[0] + l * cy - w * sy, c.obb.center_m[1] + l * sy + w * cy,
          c.obb.center_m[2] + h]);
      } else {
        out.push([(k & 1) ? c.aabb.max_m[0] : c.aabb.min_m[0], (k & 2) ? c.aabb.max_m[1] : c.aabb.min_m[1],
          (k & 4) ? c.aabb.max_m[2] : c.aabb.min_m[2]]);
      }
    }
    return out;
  }
  const edges = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
  function lines(list, segmentsOf, colorOf) {
    const xyz = [], col = [];
    for (const c of list) {
      const color = colorOf(c);
      for (const [a, b] of segmentsOf(c)) {
        xyz.push(...a, ...b);
        col.push(...color, ...color);
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(xyz), 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(col), 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
  }
  const light = (c) => c.color.map((v) => (v + 255) / 510);
  const boxSegments = (oriented) => (c) => {
    const k = boxCorners(c, oriented);
    return edges.map(([i, j]) => [k[i], k[j]]);
  };
  const obbLines = lines(clusters, boxSegments(true), light);
  const aabbLines = lines(clusters, boxSegments(false), () => [0.75, 0.75, 0.75]);
  const centreLines = lines(clusters, (c) => [[[0, 0, 0], c.centroid_m]], (c) => c.color.map((v) => v / 320));
  aabbLines.visible = false;
  centreLines.visible = false;
  scene.add(obbLines, aabbLines, centreLines);
  let highlight = null;

  // Rings every 10 m on the ground for scale.
  scene.add(lines([10, 20, 30, 40, 50], (r) => {
    const out = [];
    for (let k = 0; k < 128; ++k) {
      const a0 = (2 * Math.PI * k) / 128, a1 = (2 * Math.PI * (k + 1)) / 128;
      out.push([[r * Math.cos(a0), r * Math.sin(a0), data.ground_z_m], [r * Math.cos(a1), r * Math.sin(a1), data.ground_z_m]]);
    }
    return out;
  }, () => [0.23, 0.24, 0.29]));

  let needsRender = true;
  const requestRender = () => { needsRender = true; };
  controls.addEventListener('change', requestRender);

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    // Pixels per metre at unit depth, times the device pixel ratio.
    uniforms.scale.value = (h * renderer.getPixelRatio()) / (2 * Math.tan((camera.fov * Math.PI) / 360));
    requestRender();
  }
  window.addEventListener('resize', resize);

  // Controls panel.
  document.getElementById('title').textContent = data.title;
  document.getElementById('summary').textContent =
    `${count.toLocaleString('en')} points · ${clusters.length} clusters · ` +
    `${data.ground_points.toLocaleString('en')} ground · ${data.unassigned_points.toLocaleString('en')} unassigned`;
  const modeSelect = document.getElementById('color-mode');
  for (const name of Object.keys(colorModes)) modeSelect.add(new Option(name, name));
  modeSelect.addEventListener('change', () => {
    rgb.set(colorModes[modeSelect.value]);
    rgbAttribute.needsUpdate = true;
    requestRender();
  });
  const bindToggle = (id, apply) => {
    const box = document.getElementById(id);
    box.addEventListener('change', () => { apply(box.checked); requestRender(); });
  };
  bindToggle('show-ground', (on) => { uniforms.showGround.value = on ? 1 : 0; });
  bindToggle('show-unassigned', (on) => { uniforms.showUnassigned.value = on ? 1 : 0; });
  bindToggle('show-obb', (on) => { obbLines.visible = on; });
  bindToggle('show-aabb', (on) => { aabbLines.visible = on; });
  bindToggle('show-lines', (on) => { centreLines.visible = on; });
  const sizeSlider = document.getElementById('point-size');
  sizeSlider.addEventListener('input', () => { uniforms.size.value = Number(sizeSlider.value); requestRender(); });

  // Cluster table: click a row to select the cluster and fly to it; click a heading to sort.
  const tbody = document.querySelector('#clusters tbody');
  const rows = new Map();
  for (const c of clusters) {
    const tr = document.createElement('tr');
    tr.dataset.id = c.id;
    const size = c.obb.size_m.map((v) => v.toFixed(1)).join('×');
    tr.innerHTML = `<td>${c.id}</td><td><span class="swatch" style="background:rgb(${c.color.join(',')})"></span></td>` +
      `<td>${c.points}</td><td>${c.distance_m.toFixed(1)}</td><td>${size}</td>`;
    tr.addEventListener('click', () => select(c.id, true));
    rows.set(c.id, tr);
    tbody.appendChild(tr);
  }
  let sortKey = 'id', sortUp = true;
  for (const th of document.querySelectorAll('#clusters th[data-key]')) {
    th.addEventListener('click', () => {
      const key = th.dataset.key;
      sortUp = key === sortKey ? !sortUp : true;
      sortKey = key;
      const sorted = [...clusters].sort((a, b) => (sortUp ? 1 : -1) * (a[key] - b[key]) || a.id - b.id);
      for (const c of sorted) tbody.appendChild(rows.get(c.id));
    });
  }

  const ease = (t) => (t < 0.5 ? 4 * t * t * t : 1 - Math.pow(-2 * t + 2, 3) / 2);
  function flyTo(c) {
    const target = new THREE.Vector3(...c.centroid_m);
    const radius = Math.max(1.0, 0.5 * Math.hypot(...c.obb.size_m));
    const distance = (2.2 * radius) / Math.tan((camera.fov * Math.PI) / 360);
    const direction = camera.position.clone().sub(controls.target).normalize();
    const endPosition = target.clone().addScaledVector(direction, distance);
    const startPosition = camera.position.clone(), startTarget = controls.target.clone();
    const start = performance.now(), duration = 700;
    state.animating = true;
    const step = (now) => {
      const t = Math.min(1, (now - start) / duration), e = ease(t);
      camera.position.lerpVectors(startPosition, endPosition, e);
      controls.target.lerpVectors(startTarget, target, e);
      controls.update();
      requestRender();
      if (t < 1) requestAnimationFrame(step);
      else state.animating = false;
    };
    requestAnimationFrame(step);
  }

  function select(id, fly) {
    if (state.selected >= 0 && rows.has(state.selected)) rows.get(state.selected).classList.remove('selected');
    if (highlight) {
      scene.remove(highlight, highlight.userData.edges);
      highlight.geometry.dispose();
      highlight.userData.edges.geometry.dispose();
      highlight = null;
    }
    state.selected = id;
    uniforms.selected.value = id;
    for (const other of [obbLines, aabbLines, centreLines]) {
      other.material.transparent = id >= 0;
      other.material.opacity = id >= 0 ? 0.25 : 1;
      other.material.needsUpdate = true;
    }
    if (id >= 0) {
      const c = clusters[id];
      const row = rows.get(id);
      row.classList.add('selected');
      row.scrollIntoView({ block: 'nearest' });
      // A translucent yellow box with its edges, always on top of the points and other boxes.
      highlight = new THREE.Mesh(new THREE.BoxGeometry(...c.obb.size_m.map((v) => Math.max(v, 0.05))),
        new THREE.MeshBasicMaterial({ color: 0xfff240, transparent: true, opacity: 0.3, depthTest: false, depthWrite: false }));
      highlight.position.set(...c.obb.center_m);
      highlight.rotation.z = c.obb.yaw_rad;
      highlight.renderOrder = 10;
      const edgesOf = lines([c], (x) => [...boxSegments(true)(x), ...boxSegments(false)(x)], () => [1, 0.95, 0.25]);
      edgesOf.material.depthTest = false;
      edgesOf.renderOrder = 11;
      edgesOf.position.set(0, 0, 0);
      highlight.userData.edges = edgesOf;
      scene.add(highlight, edgesOf);
      if (fly) flyTo(c);
    }
    requestRender();
  }
  window.addEventListener('keydown', (e) => { if (e.key === 'Escape') select(-1, false); });

  // Hover: the nearest cluster box under the pointer.
  const raycaster = new THREE.Raycaster();
  const tooltip = document.getElementById('tooltip');
  const boxes = clusters.map((c) => new THREE.Box3(new THREE.Vector3(...c.aabb.min_m), new THREE.Vector3(...c.aabb.max_m)));
  const hit = new THREE.Vector3();
  let pointer = null;
  canvas.addEventListener('pointermove', (e) => { pointer = e; requestRender(); });
  canvas.addEventListener('pointerleave', () => { pointer = null; tooltip.hidden = true; });
  function updateHover() {
    if (!pointer) return;
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((pointer.clientX - rect.left) / rect.width) * 2 - 1,
      -((pointer.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    let best = -1, bestDistance = Infinity;
    for (let i = 0; i < boxes.length; ++i) {
      if (raycaster.ray.intersectBox(boxes[i], hit)) {
        const d = hit.distanceTo(raycaster.ray.origin);
        if (d < bestDistance) { bestDistance = d; best = i; }
      }
    }
    state.hovered = best;
    if (best < 0) { tooltip.hidden = true; return; }
    const c = clusters[best];
    tooltip.textContent = `cluster ${c.id} · ${c.points} points · ${c.distance_m.toFixed(1)} m from the sensor`;
    tooltip.style.left = `${pointer.clientX - rect.left + 14}px`;
    tooltip.style.top = `${pointer.clientY - rect.top + 14}px`;
    tooltip.hidden = false;
  }

  function frame() {
    requestAnimationFrame(frame);
    if (!needsRender) return;
    needsRender = false;
    updateHover();
    renderer.render(scene, camera);
    state.frames += 1;
    if (!state.ready) state.ready = true;
  }
  resize();
  requestAnimationFrame(frame);

  // For tests and measurements: the state, selection, and the mean time of n rendered frames
  // (the camera orbiting the target), in milliseconds.
  window.lidarclustViewer = {
    state, select,
    // Where a cluster's centre is on the canvas, CSS pixels from its top left corner.
    screenOf(id) {
      const p = new THREE.Vector3(...clusters[id].centroid_m).project(camera);
      return [((p.x + 1) / 2) * canvas.clientWidth, ((1 - p.y) / 2) * canvas.clientHeight];
    },
    benchmark(n) {
      const gl = renderer.getContext();
      const pixels = new Uint8Array(4);
      const start = performance.now();
      for (let i = 0; i < n; ++i) {
        camera.position.applyAxisAngle(new THREE.Vector3(0, 0, 1), 0.02);
        camera.lookAt(controls.target);
        renderer.render(scene, camera);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixels);  // wait for the GPU
      }
      controls.update();
      requestRender();
      return (performance.now() - start) / n;
    },
  };
})();
