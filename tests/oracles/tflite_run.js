#!/usr/bin/env node
// Runs a .tflite model in the real TensorFlow Lite interpreter (tfjs-tflite's WASM build of TFLite) and
// prints its outputs: an independent oracle for nnfc's export/ and firmware/nn.
//
//   node tflite_run.js MODEL.tflite --input x0,x1,...      one inference
//   node tflite_run.js MODEL.tflite --inputs FILE          one inference per line of FILE (comma-separated)
//   node tflite_run.js MODEL.tflite --info                 input/output tensor types and shapes as JSON
//
// Values are in the input tensor's own type (decimals for float32, integers for int8); each output line is
// the first output tensor's values, comma-separated (float32 printed exactly, as the shortest decimal that
// reads back to the same double). Exit status 1 with a message on stderr on any error.
'use strict';
const fs = require('fs');
const path = require('path');
const vm = require('vm');

function fail(msg) {
  process.stderr.write(`tflite_run: ${msg}\n`);
  process.exit(1);
}

// tfjs-tflite is built for browsers and web workers. Make this process look like a worker whose
// importScripts() evaluates the package's local non-threaded SIMD build and hands it the .wasm bytes, so
// nothing is fetched from anywhere.
function installWorkerShim() {
  const wasmDir = path.join(__dirname, 'node_modules/@tensorflow/tfjs-tflite/wasm');
  const jsFile = path.join(wasmDir, 'tflite_web_api_cc_simd.js');
  const wasmFile = path.join(wasmDir, 'tflite_web_api_cc_simd.wasm');
  if (!fs.existsSync(jsFile) || !fs.existsSync(wasmFile)) {
    fail(`missing ${jsFile} or its .wasm: run 'npm ci' in ${__dirname} (scripts/setup.sh does)`);
  }
  globalThis.self = globalThis;
  globalThis.location = { href: 'file://' + wasmDir + '/', origin: 'file://', protocol: 'file:' };
  globalThis.importScripts = () => {
    vm.runInThisContext(fs.readFileSync(jsFile, 'utf8'), { filename: jsFile });
    const factory = globalThis.tflite_web_api_ModuleFactory;
    if (typeof factory !== 'function') fail(`${jsFile} did not define tflite_web_api_ModuleFactory`);
    const wasmBinary = fs.readFileSync(wasmFile);
    globalThis.tflite_web_api_ModuleFactory = (opts) => factory({ ...opts, wasmBinary });
  };
}

function parseArgs(argv) {
  const args = { model: null, lines: null, info: false };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--input') {
      if (i + 1 >= argv.length) fail('--input needs a value');
      args.lines = [argv[++i]];
    } else if (a === '--inputs') {
      if (i + 1 >= argv.length) fail('--inputs needs a file');
      const f = argv[++i];
      let text;
      try { text = fs.readFileSync(f, 'utf8'); } catch (e) { fail(`cannot read ${f}: ${e.message}`); }
      args.lines = text.split('\n').filter((l) => l.trim() !== '');
    } else if (a === '--info') {
      args.info = true;
    } else if (args.model === null) {
      args.model = a;
    } else {
      fail(`unexpected argument '${a}'`);
    }
  }
  if (args.model === null) fail('usage: tflite_run.js MODEL.tflite (--input x0,x1,... | --inputs FILE | --info)');
  if (!args.info && args.lines === null) fail('give --input, --inputs or --info');
  return args;
}

function parseValues(line, lineNo, tensor) {
  const parts = line.split(',').map((s) => s.trim());
  if (parts.length !== tensor.data().length) {
    fail(`input line ${lineNo}: ${parts.length} values, the input tensor holds ${tensor.data().length}`);
  }
  return parts.map((s, k) => {
    const v = Number(s);
    if (s === '' || !Number.isFinite(v)) fail(`input line ${lineNo}, value ${k}: '${s}' is not a number`);
    if (tensor.dataType !== 'float32' && !Number.isInteger(v)) {
      fail(`input line ${lineNo}, value ${k}: '${s}' is not an integer (tensor type ${tensor.dataType})`);
    }
    return v;
  });
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  let bytes;
  try { bytes = fs.readFileSync(args.model); } catch (e) { fail(`cannot read ${args.model}: ${e.message}`); }
  installWorkerShim();
  require('@tensorflow/tfjs-core');
  require('@tensorflow/tfjs-backend-cpu');
  const tflite = require('@tensorflow/tfjs-tflite');
  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  let model;
  try {
    model = await tflite.loadTFLiteModel(ab, { numThreads: 1 });
  } catch (e) {
    fail(`TFLite rejected ${args.model}: ${e && e.message ? e.message : e}`);
  }
  const runner = model.modelRunner;
  const inputs = runner.getInputs();
  const outputs = runner.getOutputs();
  if (args.info) {
    const describe = (t) => ({ name: t.name, type: t.dataType, shape: t.shape, size: t.data().length });
    process.stdout.write(JSON.stringify({ inputs: inputs.map(describe), outputs: outputs.map(describe) }) + '\n');
    return;
  }
  if (inputs.length !== 1) fail(`model has ${inputs.length} input tensors; this tool feeds exactly one`);
  const out = [];
  args.lines.forEach((line, n) => {
    const values = parseValues(line, n + 1, inputs[0]);
    inputs[0].data().set(values);
    if (!runner.infer()) fail(`infer() failed on input line ${n + 1}`);
    out.push(Array.from(runner.getOutputs()[0].data()).join(','));
  });
  process.stdout.write(out.join('\n') + '\n');
}

main().catch((e) => fail(e && e.stack ? e.stack : String(e)));
