// HOBOS report page: reads the mission's data (script#report-data, written by
// src/hobos/mission/report_page.cpp), makes modules of the three.js embedded in the page, and
// builds the header, the 3-D view, the plots and the metrics table. What tests read back:
//   <body data-status="ready" data-view-pixels="N" data-view-pixels-total="M"
//         data-layer-pixels='{"layer name": N, ...}'> (what each layer draws alone);
//   svg.plot[data-plot] with data-x-min/-x-max/-y-min/-y-max (the axes' ranges) and
//     data-left/-top/-width/-height (the plot area), one polyline[data-series] per series;
//   td[data-key="path.in[0].metrics"] holding each metric as shown.

const DATA_VERSION = 2;  // kReportFormatVersion (report_page.h)
const BACKGROUND = [255, 255, 255];
const FLEET_COLOR = [40, 44, 52];
const SVG_NS = 'http://www.w3.org/2000/svg';

function checkedData(d) {
  if (d.version !== DATA_VERSION) {
    throw new Error(`this report's data is version ${d.version}, this page reads version ` +
                    `${DATA_VERSION}: write the report again with this HOBOS`);
  }
  return d;
}

// The mission's data: the page's own, or on a live page the last update's.
let data = checkedData(JSON.parse(document.getElementById('report-data').textContent));

function element(tag, attributes = {}, children = []) {
  const e = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) e.setAttribute(name, value);
  for (const child of [].concat(children)) {
    e.append(typeof child === 'string' ? document.createTextNode(child) : child);
  }
  return e;
}

function svgElement(tag, attributes = {}) {
  const e = document.createElementNS(SVG_NS, tag);
  for (const [name, value] of Object.entries(attributes)) e.setAttribute(name, value);
  return e;
}

// The page's long arrays hold differences from the value `stride` places before.
function undelta(deltas, stride) {
  const out = new Array(deltas.length);
  for (let k = 0; k < deltas.length; ++k) out[k] = k < stride ? deltas[k] : out[k - stride] + deltas[k];
  return out;
}

const css = (rgb) => `rgb(${rgb[0]},${rgb[1]},${rgb[2]})`;
const robotColor = (robot) => (robot === null ? FLEET_COLOR : data.robots[robot].color);

function swatch(rgb, dashed = false) {
  const s = element('span', { class: dashed ? 'swatch dashed' : 'swatch' });
  if (dashed) s.style.borderColor = css(rgb);
  else s.style.background = css(rgb);
  return s;
}

// Numbers as a person reads them: integers whole, others to 6 significant digits.
function formatValue(value) {
  if (value === null || value === undefined) return '\u2014';
  if (typeof value === 'number') {
    return Number.isInteger(value) ? String(value) : String(Number(value.toPrecision(6)));
  }
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  return String(value);
}

// ---------------------------------------------------------------------------------------------
// Header

function buildHeader() {
  document.title = data.title;
  const robots = element('ul', { class: 'robots' },
    data.robots.map((r) => element('li', {}, [swatch(r.color), r.name])));
  return element('header', {}, [
    element('h1', {}, data.title),
    robots,
    element('p', { class: 'summary' },
            `Drag to turn the view, scroll to zoom, right-drag to move. three.js ` +
            `${data.three_version}, embedded: this page needs no network.`),
  ]);
}

// ---------------------------------------------------------------------------------------------
// Plots: lines over simulated time, drawn as SVG.

// A round step giving about `count` ticks over `span`.
function tickStep(span, count) {
  const raw = span / count;
  const magnitude = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * magnitude >= raw) return m * magnitude;
  return 10 * magnitude;
}

function niceRange(min, max) {
  if (!(max > min)) {
    const pad = Math.abs(max) > 0 ? Math.abs(max) * 0.1 : 1;
    return niceRange(min - pad, max + pad);
  }
  const step = tickStep(max - min, 5);
  return { min: Math.floor(min / step + 1e-9) * step, max: Math.ceil(max / step - 1e-9) * step, step };
}

function linePlot(plot) {
  const width = 640, height = 280;
  const area = { left: 64, top: 14, width: width - 64 - 16, height: height - 14 - 40 };
  let tMin = Infinity, tMax = -Infinity, vMin = 0, vMax = -Infinity;
  for (const s of plot.series) {
    s.time_s.forEach((t) => { tMin = Math.min(tMin, t); tMax = Math.max(tMax, t); });
    s.values.forEach((v) => { vMin = Math.min(vMin, v); vMax = Math.max(vMax, v); });
  }
  if (!Number.isFinite(tMin)) { tMin = 0; tMax = 1; vMax = 1; }
  const x = { min: tMin, max: tMax > tMin ? tMax : tMin + 1 };
  const y = niceRange(vMin, vMax);
  const px = (t) => area.left + ((t - x.min) / (x.max - x.min)) * area.width;
  const py = (v) => area.top + area.height - ((v - y.min) / (y.max - y.min)) * area.height;
  const svg = svgElement('svg', {
    class: 'plot', viewBox: `0 0 ${width} ${height}`, 'data-plot': plot.key,
    'data-x-min': x.min, 'data-x-max': x.max, 'data-y-min': y.min, 'data-y-max': y.max,
    'data-left': area.left, 'data-top': area.top, 'data-width': area.width,
    'data-height': area.height,
  });
  const text = (content, attributes) => {
    const t = svgElement('text', attributes);
    t.textContent = content;
    svg.append(t);
  };
  for (let v = y.min; v <= y.max + y.step * 1e-6; v += y.step) {
    svg.append(svgElement('line', { class: 'grid', x1: area.left, x2: area.left + area.width,
                                    y1: py(v), y2: py(v) }));
    text(formatValue(Number(v.toPrecision(6))),
         { x: area.left - 6, y: py(v) + 4, 'text-anchor': 'end' });
  }
  const xs = niceRange(x.min, x.max);
  for (let t = xs.min; t <= x.max + xs.step * 1e-6; t += xs.step) {
    if (t < x.min - xs.step * 1e-6) continue;
    svg.append(svgElement('line', { class: 'axis', x1: px(t), x2: px(t),
                                    y1: area.top + area.height, y2: area.top + area.height + 4 }));
    text(formatValue(Number(t.toPrecision(6))),
         { x: px(t), y: area.top + area.height + 16, 'text-anchor': 'middle' });
  }
  svg.append(svgElement('rect', { class: 'axis', x: area.left, y: area.top, width: area.width,
                                  height: area.height, fill: 'none' }));
  text(plot.x_label ?? 'simulated time (s)', { x: area.left + area.width / 2, y: height - 4,
                               'text-anchor': 'middle' });
  text(plot.y_label, { x: 12, y: area.top + area.height / 2, 'text-anchor': 'middle',
                       transform: `rotate(-90 12 ${area.top + area.height / 2})` });
  const at = (x) => (plot.x_label === 'frame' ? `frame ${formatValue(x)}` : `${formatValue(x)} s`);
  const legend = element('ul', { class: 'legend' });
  for (const s of plot.series) {
    const points = s.time_s.map((t, k) => `${px(t).toFixed(2)},${py(s.values[k]).toFixed(2)}`);
    const line = svgElement('polyline', { 'data-series': s.key, points: points.join(' '),
                                          stroke: css(robotColor(s.robot)) });
    if (s.dashed) line.setAttribute('stroke-dasharray', '6 4');
    svg.append(line);
    const last = s.values.length ? s.values[s.values.length - 1] : null;
    const lastTime = s.time_s.length ? s.time_s[s.time_s.length - 1] : null;
    legend.append(element('li', {}, [
      swatch(robotColor(s.robot), s.dashed),
      `${s.name}: ${formatValue(last)} at ${at(lastTime)}`,
    ]));
  }
  return element('figure', {}, [element('figcaption', {}, plot.title), svg, legend]);
}

function buildPlots() {
  if (!data.plots.length) return null;
  return element('section', { id: 'plots' }, [
    element('h2', {}, 'Over time'),
    element('div', { class: 'plots' }, data.plots.map(linePlot)),
  ]);
}

// ---------------------------------------------------------------------------------------------
// Metrics: metrics.json as tables, the fleet's and one column per robot.

// [path, value] of every leaf: objects as a.b, arrays as a[0].
function flatten(value, path, out) {
  if (Array.isArray(value)) {
    if (!value.length) out.push([path, '']);
    value.forEach((v, i) => flatten(v, `${path}[${i}]`, out));
  } else if (value !== null && typeof value === 'object') {
    const entries = Object.entries(value);
    if (!entries.length) out.push([path, '']);
    for (const [k, v] of entries) flatten(v, path ? `${path}.${k}` : k, out);
  } else {
    out.push([path, value]);
  }
  return out;
}

function buildMetrics() {
  const metrics = data.metrics;
  const fleet = {};
  for (const [k, v] of Object.entries(metrics)) if (k !== 'robots') fleet[k] = v;
  const fleetRows = flatten(fleet, '', []).map(([key, value]) =>
    element('tr', {}, [element('th', {}, key), element('td', { 'data-key': key }, formatValue(value))]));
  const section = element('section', { id: 'metrics' }, [
    element('h2', {}, 'Metrics'),
    element('p', { class: 'note' }, 'As the mission wrote them to metrics.json (hobos map: stats.json).'),
    element('table', { id: 'fleet-metrics' }, fleetRows),
  ]);
  const robots = Array.isArray(metrics.robots) ? metrics.robots : [];
  if (robots.length) {
    const keys = [];
    const byRobot = robots.map((r) => new Map(flatten(r, '', [])));
    for (const m of byRobot) for (const k of m.keys()) if (!keys.includes(k)) keys.push(k);
    const head = element('tr', {}, [element('th', {}, 'robot'),
      ...robots.map((r, i) => element('th', {}, String(r.name ?? `robot ${i}`)))]);
    const rows = keys.map((k) => element('tr', {}, [element('th', {}, k),
      ...byRobot.map((m, i) => element('td', { 'data-key': `robots[${i}].${k}` },
                                       m.has(k) ? formatValue(m.get(k)) : ''))]));
    section.append(element('table', { id: 'robot-metrics' }, [head, ...rows]));
  }
  return section;
}

// ---------------------------------------------------------------------------------------------
// The 3-D view

// three.js is in the page as text; each file becomes a module at a blob: URL, its imports
// pointed at the others'.
async function loadThree() {
  const text = (id) => document.getElementById(id).textContent;
  const moduleUrl = (source) => URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
  const pointImport = (source, from, url, file) => {
    if (!source.includes(from)) throw new Error(`${file}: its import ${from} was not found`);
    return source.replaceAll(from, JSON.stringify(url));
  };
  const core = moduleUrl(text('three-core'));
  const three = moduleUrl(pointImport(text('three-module'), '"./three.core.min.js"', core,
                                      'three.module.min.js'));
  const orbit = moduleUrl(pointImport(text('three-orbit-controls'), "'three'", three,
                                      'OrbitControls.js'));
  const THREE = await import(three);
  const { OrbitControls } = await import(orbit);
  return { THREE, OrbitControls };
}

function buildViewSection() {
  return element('section', { id: 'view-section' }, [
    element('h2', {}, 'Map and trajectories'),
    element('div', { class: 'layers', id: 'view-layers' }),
    element('div', { id: 'view' }),
    element('p', { class: 'note', id: 'view-note' }),
  ]);
}

// The view is made once; redraw() makes its layers again from `data` (a live page's updates).
function buildView({ THREE, OrbitControls }) {
  const container = document.getElementById('view');
  const width = container.clientWidth || 960;
  const height = Math.round(width * 0.6);
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height);
  renderer.localClippingEnabled = true;
  container.append(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color().setRGB(...BACKGROUND.map((c) => c / 255), THREE.SRGBColorSpace);
  const sky = new THREE.HemisphereLight(0xffffff, 0x50555c, 2.2);
  sky.position.set(0, 0, 1);
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(0.6, 0.3, 1.0);
  scene.add(sky, sun);
  const linear = (rgb) => new THREE.Color().setRGB(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255,
                                                   THREE.SRGBColorSpace);
  const cut = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
  const camera = new THREE.PerspectiveCamera(50, width / height, 0.05, 1000);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  let moved = false;  // by the reader: the view is no longer framed on what it shows
  controls.addEventListener('start', () => { moved = true; });
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    const w = container.clientWidth || width, h = Math.round(w * 0.6);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  });
  const shownLayers = new Map();  // name -> shown, kept over redraws
  let groups = [];
  let cutSetFor = null;  // the mesh the cut height was set for

  const redraw = () => {
    const step = data.position_step_m;
    for (const group of groups) {
      scene.remove(group);
      group.traverse((o) => { o.geometry?.dispose(); o.material?.dispose(); });
    }
    const layers = [];  // [name, group, shown, swatch colour or null]
    const notes = [];

    // The merged map, coloured by robot, cut above a height so that one sees inside.
    let meshBox = null;
    if (data.mesh) {
      const m = data.mesh;
      const geometry = new THREE.BufferGeometry();
      const positions = undelta(m.position_deltas, 3).map((v) => v * step);
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
      const colors = new Float32Array(m.colors.length * 3);
      const palette = m.palette.map(linear);
      m.colors.forEach((p, i) => {
        colors[3 * i] = palette[p].r; colors[3 * i + 1] = palette[p].g; colors[3 * i + 2] = palette[p].b;
      });
      geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
      const triangles = undelta(m.triangle_deltas, 1);
      geometry.setIndex(triangles);
      geometry.computeVertexNormals();
      geometry.computeBoundingBox();
      meshBox = geometry.boundingBox;
      const material = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide,
                                                       clippingPlanes: [cut] });
      const group = new THREE.Group();
      group.add(new THREE.Mesh(geometry, material));
      layers.push(['map', group, true, null]);
      notes.push(`map: ${triangles.length / 3} triangles (of ${m.source_triangles}, vertices ` +
                 `clustered on ${m.cell_m} m cells)`);
    }

    // Trajectories over the map (drawn last, not hidden by it), in a dark shade of the robot's
    // colour, which its own patches are drawn in: true solid, estimated (odometry) dashed,
    // corrected (by alignment) or localized (by vision) in a light shade.
    const kinds = { true: 'true trajectories', estimated: 'estimated (odometry)',
                    corrected: 'corrected (alignment)', localized: 'localized (vision)',
                    recorded: "recorded poses (the dataset's)" };
    const byKind = {};
    let points = 0, sourcePoints = 0;
    for (const t of data.trajectories) {
      const positions = undelta(t.position_deltas, 3).map((v, i) => v * step + (i % 3 === 2 ? 0.1 : 0));
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
      const color = linear(data.robots[t.robot].color);
      const dark = color.clone().lerp(new THREE.Color(0, 0, 0), 0.55);
      const line_style = { depthTest: false, transparent: true };
      let material;
      if (t.kind === 'estimated') {
        material = new THREE.LineDashedMaterial({ color: dark, dashSize: 0.25, gapSize: 0.15, ...line_style });
      } else if (t.kind === 'corrected' || t.kind === 'localized') {
        material = new THREE.LineBasicMaterial({ color: color.clone().lerp(new THREE.Color(1, 1, 1), 0.6),
                                                 ...line_style });
      } else {
        material = new THREE.LineBasicMaterial({ color: dark, ...line_style });
      }
      const line = new THREE.Line(geometry, material);
      line.renderOrder = 1;
      if (t.kind === 'estimated') line.computeLineDistances();
      (byKind[t.kind] ??= new THREE.Group()).add(line);
      points += positions.length / 3;
      sourcePoints += t.source_points;
    }
    for (const [kind, label] of Object.entries(kinds)) {
      if (byKind[kind]) layers.push([label, byKind[kind], kind !== 'corrected', null]);
    }
    if (data.trajectories.length) {
      notes.push(`trajectories: ${points} points (of ${sourcePoints}, within ` +
                 `${data.trajectory_tolerance_m} m of the rest)`);
    }

    // Markers: a dot and, for views, an arrow along the yaw.
    const markerLayer = (markers, size, arrow_m) => {
      const group = new THREE.Group();
      for (let robot = 0; robot < data.robots.length; ++robot) {
        const mine = markers.filter((m) => m.robot === robot);
        if (!mine.length) continue;
        const color = linear(data.robots[robot].color).lerp(new THREE.Color(0, 0, 0), 0.55);
        const over = { depthTest: false, transparent: true };
        const dots = [], arrows = [];
        for (const m of mine) {
          const [x, y, z] = m.position.map((v) => v * step);
          dots.push(x, y, z + 0.1);
          if (arrow_m > 0) {
            arrows.push(x, y, z + 0.1, x + arrow_m * Math.cos(m.yaw), y + arrow_m * Math.sin(m.yaw), z + 0.1);
          }
        }
        const dotGeometry = new THREE.BufferGeometry();
        dotGeometry.setAttribute('position', new THREE.Float32BufferAttribute(dots, 3));
        const dotsObject = new THREE.Points(dotGeometry, new THREE.PointsMaterial({ color, size, ...over }));
        dotsObject.renderOrder = 2;
        group.add(dotsObject);
        if (arrows.length) {
          const arrowGeometry = new THREE.BufferGeometry();
          arrowGeometry.setAttribute('position', new THREE.Float32BufferAttribute(arrows, 3));
          const arrowsObject = new THREE.LineSegments(arrowGeometry,
                                                      new THREE.LineBasicMaterial({ color, ...over }));
          arrowsObject.renderOrder = 2;
          group.add(arrowsObject);
        }
      }
      return group;
    };
    if (data.intentions.length) {
      layers.push(['planned views (intentions)', markerLayer(data.intentions, 0.3, 0.5), false, null]);
    }
    if (data.objects.length) {
      layers.push(['found objects', markerLayer(data.objects, 0.35, 0), true, null]);
    }
    // Cell layers (the exploration frontier): a square point per cell, off at first.
    for (const c of data.cells ?? []) {
      const centers = undelta(c.center_deltas, 3).map((v) => v * step);
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(centers, 3));
      const points = new THREE.Points(geometry, new THREE.PointsMaterial({
        color: new THREE.Color(0.95, 0.75, 0.1), size: c.cell_m, transparent: true, opacity: 0.6 }));
      const group = new THREE.Group();
      group.add(points);
      layers.push([c.name, group, false, null]);
      notes.push(`${c.name}: ${centers.length / 3} cells of ${c.cell_m} m`);
    }
    for (const [name, group, shown] of layers) {
      group.visible = shownLayers.has(name) ? shownLayers.get(name) : shown;
      scene.add(group);
    }
    groups = layers.map(([, group]) => group);

    if (!moved) {
      const box = new THREE.Box3().setFromObject(scene);
      if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
      const center = box.getCenter(new THREE.Vector3());
      const size = box.getSize(new THREE.Vector3());
      const reach = Math.max(size.x, size.y, size.z, 1);
      camera.position.set(center.x - 0.3 * reach, center.y - 0.7 * reach, center.z + 0.65 * reach);
      controls.target.copy(center);
      controls.update();
    }

    // The controls: a box per layer, the map's cut height.
    const panel = document.getElementById('view-layers');
    panel.replaceChildren();
    for (const [name, group] of layers) {
      const box = element('input', { type: 'checkbox' });
      box.checked = group.visible;
      box.addEventListener('change', () => {
        group.visible = box.checked;
        shownLayers.set(name, box.checked);
        render();
      });
      panel.append(element('label', {}, [box, ' ' + name]));
    }
    if (meshBox) {
      const low = meshBox.min.z, high = meshBox.max.z;
      if (cutSetFor !== data.mesh) cut.constant = low + 0.75 * (high - low);
      cutSetFor = data.mesh;
      const slider = element('input', { type: 'range', min: low, max: high + 0.01,
                                        step: Math.max((high - low) / 100, 0.01), value: cut.constant });
      const shown = element('span', {}, `${cut.constant.toFixed(2)} m`);
      slider.addEventListener('input', () => {
        cut.constant = Number(slider.value);
        shown.textContent = `${cut.constant.toFixed(2)} m`;
        render();
      });
      panel.append(element('label', {}, ['map below z ', slider, ' ', shown]));
    }
    document.getElementById('view-note').textContent = notes.join('; ');
    render();

    // What the first frame drew: the pixels that are not the background, read as the page
    // shows them (through a 2-D canvas, which does not stall WebGL as its readPixels does);
    // then what each layer draws alone, the others hidden for one frame.
    const w = renderer.domElement.width, h = renderer.domElement.height;
    const probe = element('canvas', { width: w, height: h });
    const context = probe.getContext('2d', { willReadFrequently: true });
    const drawnPixels = () => {
      context.clearRect(0, 0, w, h);
      context.drawImage(renderer.domElement, 0, 0);
      const pixels = context.getImageData(0, 0, w, h).data;
      let drawn = 0;
      for (let i = 0; i < pixels.length; i += 4) {
        if (Math.abs(pixels[i] - BACKGROUND[0]) > 8 || Math.abs(pixels[i + 1] - BACKGROUND[1]) > 8 ||
            Math.abs(pixels[i + 2] - BACKGROUND[2]) > 8) ++drawn;
      }
      return drawn;
    };
    document.body.dataset.viewPixels = String(drawnPixels());
    document.body.dataset.viewPixelsTotal = String(w * h);
    const shown = groups.map((g) => g.visible);
    const alone = {};
    for (const [name, group] of layers) {
      for (const g of groups) g.visible = g === group;
      render();
      alone[name] = drawnPixels();
    }
    groups.forEach((g, k) => { g.visible = shown[k]; });
    render();
    document.body.dataset.layerPixels = JSON.stringify(alone);
  };
  redraw();
  return { redraw };
}

// ---------------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------------
// A live page (`hobos explore --serve`): served by HOBOS, it connects back to the server and
// draws itself again with each update. What tests read back:
//   <body data-live="connecting|open|ended|closed" data-live-updates="N"
//         data-live-time-s="T" (the last update's simulated time) data-live-first-time-s="T0">

let header = buildHeader();
let plots = buildPlots();
let metrics = buildMetrics();
const liveNote = element('p', { class: 'note live', id: 'live-status' });
document.body.append(header, liveNote, buildViewSection());
if (plots) document.body.append(plots);
document.body.append(metrics);
let view = null;

// Header, plots and table again from `data`, and the view's layers.
function redraw() {
  const newHeader = buildHeader(), newPlots = buildPlots(), newMetrics = buildMetrics();
  header.replaceWith(newHeader);
  if (plots && newPlots) plots.replaceWith(newPlots);
  else if (plots) plots.remove();
  else if (newPlots) metrics.before(newPlots);
  metrics.replaceWith(newMetrics);
  [header, plots, metrics] = [newHeader, newPlots, newMetrics];
  if (view) view.redraw();
}

function connectLive() {
  if (!data.live) return;
  const live = document.body.dataset;
  if (location.protocol !== 'http:' && location.protocol !== 'https:') {
    liveNote.textContent = 'A live page: open it from the address `hobos explore --serve` gave.';
    return;
  }
  live.live = 'connecting';
  live.liveUpdates = '0';
  liveNote.textContent = 'Live: connecting to the mission\u2026';
  const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
  const socket = new WebSocket(`${scheme}://${location.host}/live`);
  socket.addEventListener('open', () => {
    live.live = 'open';
    liveNote.textContent = 'Live: waiting for the mission\u2019s first update\u2026';
  });
  socket.addEventListener('message', (event) => {
    const message = JSON.parse(event.data);
    if (message.type !== 'report') return;
    data = checkedData(message.data);
    live.liveUpdates = String(Number(live.liveUpdates) + 1);
    live.liveTimeS = String(message.time_s);
    if (live.liveFirstTimeS === undefined) live.liveFirstTimeS = String(message.time_s);
    if (message.final) {
      live.live = 'ended';
      liveNote.textContent = `The mission ended at ${formatValue(message.time_s)} s ` +
                             'simulated: this is its final report.';
    } else {
      liveNote.textContent = `Live: ${formatValue(message.time_s)} s simulated ` +
                             `(update ${live.liveUpdates}); the map comes when the mission ends.`;
    }
    redraw();
  });
  socket.addEventListener('close', () => {
    if (live.live === 'ended') return;
    live.live = 'closed';
    liveNote.textContent = 'The connection to the mission closed: this page holds its last ' +
                           'update. The report is report.html in the mission\u2019s folder.';
  });
}

connectLive();
try {
  view = buildView(await loadThree());
  document.body.dataset.status = 'ready';
} catch (error) {
  document.body.dataset.status = 'error';
  document.getElementById('view').textContent = `The 3-D view could not be drawn: ${error.message}`;
  throw error;
}
