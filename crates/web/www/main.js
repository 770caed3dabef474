// The page: picks the level (a shipped one by `?level=NAME`, or files
// opened or dropped), fetches what it names, and hands the files to the
// wasm window. Everything the window does is the Rust side's; this file
// moves files and messages between it and the page.
import init, * as raygate from './pkg/web.js';

const params = new URLSearchParams(location.search);
const statusLine = document.getElementById('status');
const problem = document.getElementById('problem');
const canvas = document.getElementById('view');

// What tests read: the window's news as it arrives.
const state = window.raygate = {
  started: null, presented: 0, pose: null, renderer: null, poses: [], failed: null, refused: [], level: null,
};

const NO_WEBGPU =
  'This page needs WebGPU, which this browser does not offer{why}.\n' +
  'Use a recent Chrome, Edge or Safari; on Linux start Chromium with ' +
  '--enable-unsafe-webgpu (or enable chrome://flags/#enable-unsafe-webgpu); ' +
  'in Firefox set dom.webgpu.enabled in about:config.';

function show(message) {
  problem.textContent = message;
  problem.hidden = false;
}

function say(message) {
  statusLine.textContent = message;
}

function onNews(kind, json) {
  const news = JSON.parse(json);
  switch (kind) {
    case 'started':
      state.started = news;
      state.level = news.level;
      say(`${news.level}: ${news.tracer}`);
      break;
    case 'level':
      state.level = news.level;
      say(`${news.level}: ${state.started?.tracer ?? ''}`);
      break;
    case 'presented':
      state.presented = news.frames;
      state.pose = news.pose;
      state.renderer = news.renderer;
      break;
    case 'pose':
      state.poses.push(news);
      break;
    case 'refused':
      state.refused.push(news.message);
      show(`${news.message}\n(keeping the last good level)`);
      break;
    case 'failed':
      state.failed = news.message;
      show(news.message);
      say('stopped');
      break;
  }
}

async function fetchBytes(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${response.statusText}`);
  return new Uint8Array(await response.arrayBuffer());
}

const baseName = (name) => name.split('/').pop();
const isLevel = (name) => /\.(txt|gltf|glb)$/i.test(name);

// The models `file` names that `files` lacks, fetched from the shipped ones.
async function addShippedModels(file, files, manifest) {
  if (!/\.txt$/i.test(file)) return;
  // Models are found by base name, as the wasm side finds them.
  const given = new Set([...files.keys()].map(baseName));
  for (const model of raygate.models_named(files.get(file), file)) {
    const candidates = raygate.model_file_names(model);
    if (candidates.some((c) => given.has(baseName(c)))) continue;
    const shipped = candidates.find((c) => manifest.models.includes(c));
    if (shipped) files.set(shipped, await fetchBytes(`levels/${shipped}`));
  }
}

async function shippedLevel(name, manifest) {
  const file = manifest.levels.find((f) => f === name || f.replace(/\.[^.]+$/, '') === name);
  if (!file) {
    const names = manifest.levels.map((f) => f.replace(/\.[^.]+$/, '')).join(', ');
    throw new Error(`there is no shipped level "${name}": choose one of ${names}`);
  }
  const files = new Map([[file, await fetchBytes(`levels/${file}`)]]);
  await addShippedModels(file, files, manifest);
  return { file, files };
}

async function readFiles(list, manifest) {
  const files = new Map();
  for (const f of list) files.set(f.webkitRelativePath || f.name, new Uint8Array(await f.arrayBuffer()));
  const levels = [...files.keys()].filter(isLevel);
  if (levels.length !== 1) {
    throw new Error(`open one level file (.txt, .gltf or .glb) with its models; found ${levels.length} level files among ${files.size}`);
  }
  await addShippedModels(levels[0], files, manifest);
  return { file: levels[0], files };
}

async function open(list, manifest) {
  try {
    const { file, files } = await readFiles(list, manifest);
    raygate.offer(file, files);
    problem.hidden = true;
  } catch (e) {
    state.refused.push(String(e.message ?? e));
    show(`${e.message ?? e}\n(keeping the last good level)`);
  }
}

function options() {
  const number = (key) => (params.has(key) ? Number(params.get(key)) : undefined);
  return {
    width: number('width') ?? 1280,
    height: number('height') ?? 720,
    scale: number('scale'),
    samples: number('samples'),
    max_hops: number('max_hops'),
    renderer: params.get('renderer') ?? undefined,
    tracer: params.get('tracer') ?? undefined,
    script: params.get('script') ?? undefined,
    hud: params.has('hud') ? params.get('hud') !== '0' : undefined,
  };
}

async function main() {
  if (!('gpu' in navigator)) return show(NO_WEBGPU.replace('{why}', ' (navigator.gpu is missing)'));
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) return show(NO_WEBGPU.replace('{why}', ' (it gives no adapter)'));
  await init();
  const manifest = await (await fetch('levels/manifest.json')).json();
  const picker = document.getElementById('level');
  const wanted = params.get('level') ?? 'scene0';
  for (const f of manifest.levels) {
    const name = f.replace(/\.[^.]+$/, '');
    picker.add(new Option(name, name, false, name === wanted || f === wanted));
  }
  picker.onchange = () => {
    params.set('level', picker.value);
    location.search = params.toString();
  };
  let first;
  try {
    first = await shippedLevel(wanted, manifest);
    raygate.start(canvas, first.file, first.files, JSON.stringify(options()), onNews);
  } catch (e) {
    state.failed = String(e.message ?? e);
    return show(state.failed);
  }
  document.getElementById('file').onchange = (e) => open(e.target.files, manifest);
  const stage = document.body;
  stage.ondragover = (e) => { e.preventDefault(); document.getElementById('stage').classList.add('dropping'); };
  stage.ondragleave = () => document.getElementById('stage').classList.remove('dropping');
  stage.ondrop = (e) => {
    e.preventDefault();
    document.getElementById('stage').classList.remove('dropping');
    open(e.dataTransfer.files, manifest);
  };
}

main().catch((e) => show(`raygate could not start: ${e.message ?? e}`));
