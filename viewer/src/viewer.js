// The report's 3D view: the paper plane flying along the student's curve and the
// reference's, one graded method at a time, with play/pause and a time slider.
//
// Everything it shows is numbers the grader wrote into
// <script type="application/json" id="kf-motion"> (the samples of each method, the
// model's mesh, the keys, the words of the buttons); nothing of the submission's. Each
// element with data-kf-viewer becomes a view. It says how it is doing in data
// attributes (data-state: "running", or "no-webgl" where the browser has none; data-time:
// the animation time shown; data-part: the method shown; data-camera: where the camera is,
// which dragging changes), which the browser test reads.
import {
  AmbientLight,
  BufferAttribute,
  BufferGeometry,
  Color,
  DirectionalLight,
  DoubleSide,
  Group,
  Line,
  LineBasicMaterial,
  LineDashedMaterial,
  Mesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Quaternion,
  Scene,
  Vector3,
  WebGLRenderer,
} from "three";
import {OrbitControls} from "three/examples/jsm/controls/OrbitControls.js";

const STUDENT = 0xc0392b;
const REFERENCE = 0x2c7bb6;

function element(tag, attributes = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function planeMesh(model, colour, opacity) {
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new BufferAttribute(new Float32Array(model.vertices.flat()), 3));
  geometry.setIndex(model.faces.flat());
  geometry.computeVertexNormals();
  const material = new MeshLambertMaterial({color: colour, side: DoubleSide, transparent: opacity < 1, opacity});
  return new Mesh(geometry, material);
}

// A path as lines, broken before each sample in breaks (where the path jumps at a key) and
// where a sample is no number.
function pathLine(points, colour, dashed, breaks = []) {
  const material = dashed ? new LineDashedMaterial({color: colour, dashSize: 0.2, gapSize: 0.12})
                          : new LineBasicMaterial({color: colour});
  const group = new Group();
  let run = [];
  const flush = () => {
    if (run.length > 1) {
      const line = new Line(new BufferGeometry().setFromPoints(run), material);
      if (dashed) line.computeLineDistances();
      group.add(line);
    }
    run = [];
  };
  points.forEach((p, i) => {
    if (breaks.includes(i)) flush();
    if (p.some((x) => x === null)) flush();
    else run.push(new Vector3(...p));
  });
  flush();
  return group;
}

// The pose at animation time t: positions interpolated linearly, rotations by slerp,
// between the two samples around t; null where a sample is no number (NaN in the grading).
function poseAt(track, times, t) {
  let i = 0;
  while (i + 2 < times.length && times[i + 1] <= t) i += 1;
  const span = times[i + 1] - times[i];
  const u = span > 0 ? Math.min(1, Math.max(0, (t - times[i]) / span)) : 0;
  const a = track.positions[i], b = track.positions[i + 1];
  const numbers = [a, b, track.quaternions[i], track.quaternions[i + 1]];
  if (numbers.some((row) => row.some((x) => x === null))) return null;
  const position = new Vector3(a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]));
  const qa = new Quaternion(...track.quaternions[i]), qb = new Quaternion(...track.quaternions[i + 1]);
  return {position, quaternion: new Quaternion().slerpQuaternions(qa, qb, u)};
}

function view(container, data) {
  const words = data.words;
  const canvas = element("canvas", {width: "640", height: "400"});
  canvas.style.width = "100%";
  canvas.style.maxWidth = "640px";
  canvas.style.height = "auto";
  const select = element("select", {"aria-label": words.method});
  for (const m of data.methods) select.appendChild(element("option", {value: m.part}, m.title));
  const play = element("button", {type: "button"}, words.pause);
  const marks = element("datalist", {id: `kf-keys-${Math.random().toString(36).slice(2)}`});
  for (const k of data.key_times || []) marks.appendChild(element("option", {value: String(k)}));
  const slider = element("input", {type: "range", min: "0", max: String(data.duration), step: "0.01", value: "0",
                                   list: marks.id});
  slider.setAttribute("aria-label", words.time);
  const clock = element("span", {}, "t = 0.00 s");
  const largest = element("button", {type: "button", "data-kf": "largest"}, words.largest);
  const reset = element("button", {type: "button", "data-kf": "reset"}, words.reset);
  const legend = element("p", {}, words.legend);
  const controls = element("div", {class: "kf-controls"});
  controls.append(select, play, slider, clock, largest, reset, marks);
  container.append(canvas, controls, legend);

  let renderer;
  try {
    renderer = new WebGLRenderer({canvas, antialias: true});
  } catch (e) {
    container.dataset.state = "no-webgl";
    container.replaceChildren(element("p", {}, words.no_webgl));
    return;
  }
  const scene = new Scene();
  scene.background = new Color(0xf4f6f8);
  scene.add(new AmbientLight(0xffffff, 1.2), new DirectionalLight(0xffffff, 1.5));
  const keys = new Points(new BufferGeometry().setFromPoints(data.keys.map((p) => new Vector3(...p))),
                          new PointsMaterial({color: 0x222222, size: 0.18}));
  scene.add(keys);
  const student = planeMesh(data.model, STUDENT, 1), reference = planeMesh(data.model, REFERENCE, 0.35);
  scene.add(student, reference);
  const paths = new Group();
  scene.add(paths);

  const box = data.keys.reduce((b, p) => ({min: b.min.map((v, i) => Math.min(v, p[i])),
                                           max: b.max.map((v, i) => Math.max(v, p[i]))}),
                               {min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity]});
  const centre = new Vector3(...box.min.map((v, i) => (v + box.max[i]) / 2));
  const size = Math.max(...box.max.map((v, i) => v - box.min[i]), 2);
  const camera = new PerspectiveCamera(40, 640 / 400, 0.1, 200);
  const home = centre.clone().add(new Vector3(0, size * 0.45, size * 1.25));
  camera.position.copy(home);
  camera.lookAt(centre);
  // orbit, zoom and pan with the mouse or a finger (three.js's own controls)
  const orbit = new OrbitControls(camera, canvas);
  orbit.target.copy(centre);
  orbit.update();
  const said = () => { container.dataset.camera = camera.position.toArray().map((x) => x.toFixed(3)).join(","); };
  orbit.addEventListener("change", said);
  said();
  reset.onclick = () => {
    camera.position.copy(home);
    orbit.target.copy(centre);
    orbit.update();
  };

  let method = data.methods[0];
  function choose(part) {
    method = data.methods.find((m) => m.part === part) || data.methods[0];
    container.dataset.part = method.part;
    paths.clear();
    paths.add(pathLine(method.reference.positions, REFERENCE, true),
              pathLine(method.student.positions, STUDENT, false, method.student.breaks));
  }
  select.onchange = () => choose(select.value);
  choose(method.part);

  let playing = true, t = 0, last = performance.now();
  play.onclick = () => {
    playing = !playing;
    play.textContent = playing ? words.pause : words.play;
  };
  // the moment the two planes are furthest apart (position and turn), paused there
  largest.onclick = () => {
    let best = 0, at = 0;
    method.times.forEach((time, i) => {
      const a = poseAt(method.student, method.times, time), b = poseAt(method.reference, method.times, time);
      if (!a || !b) return;
      const apart = a.position.distanceTo(b.position) + a.quaternion.angleTo(b.quaternion);
      if (apart > best) best = apart, at = time;
    });
    t = at;
    playing = false;
    play.textContent = words.play;
  };
  slider.oninput = () => {
    t = Number(slider.value);
    playing = false;
    play.textContent = words.play;
  };
  function frame(now) {
    const dt = Math.min(0.1, (now - last) / 1000);  // the lecture's clamp, here too
    last = now;
    if (playing) t = (t + dt) % data.duration;
    slider.value = String(t);
    clock.textContent = `t = ${t.toFixed(2)} s`;
    container.dataset.time = t.toFixed(3);
    for (const [mesh, track] of [[student, method.student], [reference, method.reference]]) {
      const pose = poseAt(track, method.times, t);
      mesh.visible = pose !== null;
      if (pose) {
        mesh.position.copy(pose.position);
        mesh.quaternion.copy(pose.quaternion);
      }
    }
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  container.dataset.state = "running";
  requestAnimationFrame(frame);
}

function start() {
  const source = document.getElementById("kf-motion");
  if (!source) return;
  const data = JSON.parse(source.textContent);
  for (const container of document.querySelectorAll("[data-kf-viewer]")) view(container, data);
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
else start();
