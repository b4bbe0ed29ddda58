#!/usr/bin/env node
// A ground station written with node-mavlink (an independent MAVLink 2 implementation) against
// `nnfc sitl` over UDP on 127.0.0.1 only:
//   mavlink_gcs.js NNFC [--garbage]
// It listens on a free loopback port, starts `NNFC sitl --speed 10 --duration-s 120 --mavlink
// udp:127.0.0.1:PORT`, answers to the address the heartbeats come from, and checks: heartbeats with
// PX4's identity and mode encoding (POSCTL 3 << 16); the full parameter list equal to `NNFC params
// --json` (names, values, count), a set and read-back; AVAILABLE_MODES naming "neural" as
// AUTO.EXTERNAL1; arm and takeoff acknowledged, AUTO.TAKEOFF reported, the altitude rising to the takeoff height; DO_SET_MODE into the
// neural mode (custom_mode 4 << 16 | 11 << 24); offboard and a 1 m step reached within 5 cm; a refusal
// answered with COMMAND_ACK and STATUSTEXT; land and disarm; PX4's telemetry in hover (VFR_HUD, PWM
// outputs, BATTERY_STATUS, SYS_STATUS's battery). Before the flight, what QGroundControl asks
// on connection: AUTOPILOT_VERSION (two ways), PROTOCOL_VERSION, AVAILABLE_MODES_MONITOR, empty mission,
// fence and rally lists. Between takeoff and the neural mode, MAVLink FTP: a good policy
// (models/x500_ppo.tflite) uploaded and switched to (MAV_CMD_USER_1: COMMAND_ACK accepted, a STATUSTEXT
// with the first 16 hex digits of its SHA-256, computed here with Node's crypto), then a corrupted one
// (refused with COMMAND_ACK denied and a STATUSTEXT saying why); the neural mode then flies. The ULog
// (`--ulog`, read with @foxglove/ulog) must name the good policy by its full SHA-256 before the neural
// mode was entered, and the corrupted one as refused. --garbage: 200 random datagrams are sent
// to the vehicle during the flight (from the ground station's socket and a second one) and every check
// must still hold. Exits 0 on success, 1 with the failed check.
// Like any UDP receiver it can lose datagrams when its socket's buffer is full (the kernel counts them):
// it never blocks its event loop while the vehicle talks (`NNFC params --json` runs before the vehicle
// starts: run during the flight under ASan it blocked long enough for the whole parameter list to be
// dropped), and, as QGroundControl does, it asks for missing parameters by index, but only where the
// kernel says it dropped datagrams (else the list must arrive whole).
'use strict';
const crypto = require('crypto');
const dgram = require('dgram');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, execFileSync } = require('child_process');
const { makeWaiters } = require('./mavlink_waiters');
const { PassThrough } = require('stream');
const { minimal, standard, common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, MSG_ID_MAGIC_NUMBER } =
  require('node-mavlink');

const args = process.argv.slice(2);
const nnfc = args[0];
const garbage = args.includes('--garbage');
if (!nnfc) {
  console.error('usage: mavlink_gcs.js NNFC [--garbage]');
  process.exit(2);
}
const REG = { ...minimal.REGISTRY, ...standard.REGISTRY, ...common.REGISTRY };
// PROTOCOL_VERSION (id 300) is not in node-mavlink 2.3.0's registry: its CRC_EXTRA as the MAVLink spec
// publishes it, and its payload decoded here (uint16 version, min_version, max_version).
const PROTOCOL_VERSION_ID = 300;
const magicNumbers = { ...MSG_ID_MAGIC_NUMBER, [PROTOCOL_VERSION_ID]: 217 };
let protocolVersion = null;
const POSCTL = 3 << 16, AUTO_TAKEOFF = (4 << 16) | (2 << 24), NEURAL = ((4 << 16) | (11 << 24)) >>> 0,
  OFFBOARD = 6 << 16, AUTO_LAND = ((4 << 16) | (6 << 24)) >>> 0;
const HOME_AMSL = 488;

const fail = (what) => {
  console.error(`FAIL: ${what}`);
  if (texts.length) console.error(`  last STATUSTEXTs: ${texts.slice(-3).map((t) => JSON.stringify(t)).join(', ')}`);
  cleanup(1);
};
let child = null;
let sock = null;
let junk = null;
function cleanup(code) {
  if (child && child.exitCode === null) child.kill('SIGINT');
  if (sock) sock.close();
  if (junk) junk.close();
  fs.rmSync(path.dirname(ulogFile), { recursive: true, force: true });
  process.exit(code);
}
const watchdog = setTimeout(() => fail('timed out (90 s wall clock)'), 90000);

// The latest of each message, and waiters.
const latest = new Map();
const texts = [];
const textIds = new Map();  // STATUSTEXT id -> index in texts
const waiters = makeWaiters((why) => fail(why));
let vehicle = null;  // { address, port } of the vehicle's socket
let heartbeats = 0;
let reRequested = 0;  // parameters asked for by index after the list
const seenModes = new Set();
let maxAlt = -1e9;
const params = new Map();
const availableModes = new Map();

const input = new PassThrough();
input.pipe(new MavLinkPacketSplitter({}, { magicNumbers })).pipe(new MavLinkPacketParser()).on('data', (p) => {
  if (p.header.msgid === PROTOCOL_VERSION_ID) {
    const b = Buffer.alloc(22);
    p.payload.copy(b);  // zero-extend a truncated payload
    protocolVersion = { version: b.readUInt16LE(0), min: b.readUInt16LE(2), max: b.readUInt16LE(4) };
  }
  const cls = REG[p.header.msgid];
  if (!cls) return;
  const m = p.protocol.data(p.payload, cls);
  m.header = p.header;
  latest.set(cls.MSG_NAME, m);
  if (cls.MSG_NAME === 'HEARTBEAT') {
    heartbeats++;
    seenModes.add(m.customMode >>> 0);
  }
  if (cls.MSG_NAME === 'GLOBAL_POSITION_INT') maxAlt = Math.max(maxAlt, m.relativeAlt / 1000);
  if (cls.MSG_NAME === 'STATUSTEXT') {  // chunks of one text (id != 0) joined
    const text = m.text.replace(/\0.*$/s, '');
    if (m.id && m.chunkSeq > 0 && textIds.get(m.id) === texts.length - 1) texts[texts.length - 1] += text;
    else texts.push(text);
    if (m.id) textIds.set(m.id, texts.length - 1);
  }
  if (cls.MSG_NAME === 'PARAM_VALUE') params.set(m.paramId, m);
  if (cls.MSG_NAME === 'AVAILABLE_MODES') availableModes.set(m.modeIndex, m);
  waiters.deliver(cls.MSG_NAME, m);
});

const waitFor = waiters.waitFor;

const proto = new MavLinkProtocolV2(255, 190);
let seq = 0;
function send(msg) {
  sock.send(proto.serialize(msg, seq++ % 256), vehicle.port, vehicle.address);
}
// PX4's telemetry while hovering at 2 m, as node-mavlink decodes it: VFR_HUD (AMSL altitude, throttle,
// heading 0..359, no airspeed), the PWM outputs in us (ACTUATOR_OUTPUT_STATUS: 4 active; SERVO_OUTPUT_RAW
// port 0), BATTERY_STATUS from the simulated 4S pack and SYS_STATUS's battery fields.
async function checkHoverTelemetry() {
  const hud = await waitFor('VFR_HUD', () => true, 3, 'VFR_HUD');
  if (!Number.isNaN(hud.airspeed) || Math.abs(hud.alt - (HOME_AMSL + 2)) > 0.3 || hud.throttle < 10 ||
      hud.throttle > 90 || hud.heading < 0 || hud.heading > 359 || hud.groundspeed > 0.3)
    fail(`VFR_HUD in hover: ${JSON.stringify(hud)}`);
  const out = await waitFor('ACTUATOR_OUTPUT_STATUS', () => true, 3, 'ACTUATOR_OUTPUT_STATUS');
  if (out.active !== 4 || out.actuator.slice(0, 4).some((v) => v < 1100 || v > 1900) || out.actuator[4] !== 0)
    fail(`ACTUATOR_OUTPUT_STATUS in hover (PWM us): ${JSON.stringify(out.actuator.slice(0, 5))}, active ${out.active}`);
  const raw = await waitFor('SERVO_OUTPUT_RAW', () => true, 3, 'SERVO_OUTPUT_RAW');
  const pwm = [raw.servo1Raw, raw.servo2Raw, raw.servo3Raw, raw.servo4Raw];
  if (raw.port !== 0 || pwm.some((v) => v < 1100 || v > 1900) || raw.servo5Raw !== 0)
    fail(`SERVO_OUTPUT_RAW in hover: ${JSON.stringify(pwm)}, port ${raw.port}`);
  const bat = await waitFor('BATTERY_STATUS', () => true, 3, 'BATTERY_STATUS');
  if (bat.type !== 1 || bat.voltages.slice(0, 4).some((v) => v < 3600 || v > 4200) || bat.voltages[4] !== 65535 ||
      bat.currentBattery < 500 || bat.batteryRemaining < 90 || bat.temperature !== 32767)
    fail(`BATTERY_STATUS in hover: ${JSON.stringify({ v: bat.voltages, i: bat.currentBattery, r: bat.batteryRemaining })}`);
  const sys = await waitFor('SYS_STATUS', () => true, 3, 'SYS_STATUS');
  if (sys.voltageBattery < 14400 || sys.voltageBattery > 16800 || sys.currentBattery < 500 || sys.batteryRemaining < 90)
    fail(`SYS_STATUS battery in hover: ${sys.voltageBattery} mV, ${sys.currentBattery} cA, ${sys.batteryRemaining} %`);
}

async function command(cmd, p = [], expect = 0, what = `command ${cmd}`) {
  const c = new common.CommandLong();
  c.targetSystem = 1;
  c.targetComponent = 1;
  c.command = cmd;
  for (let i = 0; i < 7; ++i) c[`_param${i + 1}`] = p[i] === undefined ? 0 : p[i];
  const got = waitFor('COMMAND_ACK', (a) => a.command === cmd, 5, what);
  send(c);
  const a = await got;
  if (a.result !== expect) fail(`${what}: result ${a.result}, expected ${expect} (${texts.slice(-1)[0] || ''})`);
  return a;
}
// Resolves when pred() holds, polled every 10 ms, within `seconds`.
// `what` may be a function (called on failure); `every`: s between polls.
function until(pred, seconds, what, every = 0.01) {
  return new Promise((resolve) => {
    const t0 = Date.now();
    const poll = () => {
      if (pred()) return resolve();
      if (Date.now() - t0 > seconds * 1000) {
        return fail(`${typeof what === 'function' ? what() : what}: not within ${seconds} s`);
      }
      setTimeout(poll, every * 1000);
    };
    poll();
  });
}
// Datagrams the kernel dropped on the ground station's socket (receive buffer full): the last column of
// /proc/net/udp for its local port; 0 where that file is not there.
function udpDrops() {
  try {
    const port = sock.address().port.toString(16).toUpperCase().padStart(4, '0');
    for (const line of require('fs').readFileSync('/proc/net/udp', 'utf8').split('\n').slice(1)) {
      const f = line.trim().split(/\s+/);
      if (f.length > 12 && f[1].endsWith(`:${port}`)) return Number(f[f.length - 1]);
    }
  } catch (e) { /* not Linux */ }
  return 0;
}
const sleep = (s) => new Promise((r) => setTimeout(r, s * 1000));

function sendGarbage(n) {
  let s = 12345;
  const rnd = () => ((s = (Math.imul(s, 1103515245) + 12345) >>> 0) / 4294967296);
  for (let i = 0; i < n; ++i) {
    const b = Buffer.alloc(1 + Math.floor(rnd() * 280));
    for (let k = 0; k < b.length; ++k) b[k] = Math.floor(rnd() * 256);
    if (i % 3 === 0) b[0] = 0xfd;  // frame-like starts
    (i % 2 ? junk : sock).send(b, vehicle.port, vehicle.address);
  }
}

// MAVLink FTP (mavlink.io/en/services/ftp.html): the payload is seq u16, session, opcode, size,
// req_opcode, burst_complete, padding, offset u32, data[239].
let ftpSeq = 0;
async function ftp(opcode, { session = 0, offset = 0, data = Buffer.alloc(0) } = {}, what = `FTP opcode ${opcode}`) {
  const p = Buffer.alloc(251);
  const seqNo = ftpSeq++ & 0xffff;
  p.writeUInt16LE(seqNo, 0);
  p[2] = session;
  p[3] = opcode;
  p[4] = data.length;
  p.writeUInt32LE(offset, 8);
  data.copy(p, 12);
  const m = new common.FileTransferProtocol();
  m.targetNetwork = 0;
  m.targetSystem = 1;
  m.targetComponent = 1;
  m.payload = [...p];
  const got = waitFor('FILE_TRANSFER_PROTOCOL', (r) => Buffer.from(r.payload).readUInt16LE(0) === ((seqNo + 1) & 0xffff), 3, what);
  send(m);
  const r = Buffer.from((await got).payload);
  return { opcode: r[3], session: r[2], size: r[4], data: r.subarray(12, 12 + r[4]) };
}
async function upload(name, bytes) {
  const open = await ftp(6, { data: Buffer.from(`/${name}`) }, `CreateFile ${name}`);  // CreateFile
  if (open.opcode !== 128) fail(`CreateFile ${name}: NAK ${open.data[0]}`);
  for (let off = 0; off < bytes.length; off += 239) {
    const w = await ftp(7, { session: open.session, offset: off, data: bytes.subarray(off, off + 239) }, `WriteFile ${off}`);
    if (w.opcode !== 128) fail(`WriteFile ${name} at ${off}: NAK ${w.data[0]}`);
  }
  const t = await ftp(1, { session: open.session }, `TerminateSession ${name}`);
  if (t.opcode !== 128) fail(`TerminateSession ${name}: NAK ${t.data[0]}`);
}
const POLICY = path.join(__dirname, '../../models/x500_ppo.tflite');
const ulogFile = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'nnfc-gcs-')), 'sitl.ulg');

async function checkUlog(goodSha) {
  const { ULog, MessageType } = require('@foxglove/ulog');
  const { FileReader } = require('@foxglove/ulog/node');
  const u = new ULog(new FileReader(ulogFile));
  await u.open();
  const logs = [];
  for await (const m of u.readMessages()) if (m.type === MessageType.Log) logs.push(m.message);
  const switched = logs.findIndex((t) => t.startsWith(`[neural] policy policy.tflite: sha256 ${goodSha}, `));
  const neural = logs.findIndex((t, i) => i > switched && t.startsWith('[commander] mode: neural'));
  if (switched < 0) fail(`ULog: no "[neural] policy policy.tflite: sha256 ${goodSha}" (${logs.filter((t) => t.includes('neural')).join(' | ')})`);
  if (neural < 0) fail('ULog: the neural mode was not entered after the switch');
  if (!logs.some((t) => t.startsWith('[neural] uploaded policy corrupt.tflite refused: '))) fail('ULog: the refusal is not logged');
  if (logs.some((t) => t.startsWith('[neural] policy corrupt.tflite'))) fail('ULog: the corrupted policy flew');
  return logs.length;
}

async function flight() {
  const hb = await waitFor('HEARTBEAT', () => true, 15, 'first heartbeat');
  if (hb.autopilot !== 12 || hb.type !== 2) fail(`heartbeat autopilot ${hb.autopilot} type ${hb.type}`);
  if ((hb.customMode >>> 0) !== POSCTL) fail(`custom_mode ${hb.customMode}, expected POSCTL ${POSCTL}`);
  if (!(hb.baseMode & 1) || (hb.baseMode & 128)) fail(`base_mode ${hb.baseMode}`);

  // The parameter list: the same names and values as `nnfc params --json`.
  const drops0 = udpDrops();
  const req = new common.ParamRequestList();
  req.targetSystem = 1;
  req.targetComponent = 1;
  send(req);
  const indices = () => new Set([...params.values()].map((v) => v.paramIndex));
  let n = -1;
  await until(() => { const k = params.size; const quiet = k === n; n = k; return k > 0 && quiet; }, 10,
    () => `parameter list: ${params.size} PARAM_VALUEs (${udpDrops() - drops0} datagrams dropped)`, 0.5);
  for (let round = 0; round < 3 && indices().size < expected.length; ++round) {
    const dropped = udpDrops() - drops0;
    if (dropped === 0) fail(`parameter list: ${params.size} of ${expected.length}, none dropped by the kernel`);
    const have = indices();
    for (let i = 0; i < expected.length; ++i) {
      if (have.has(i)) continue;
      const r = new common.ParamRequestRead();
      r.targetSystem = 1;
      r.targetComponent = 1;
      r.paramId = '';
      r.paramIndex = i;
      send(r);
      ++reRequested;
    }
    await sleep(1);
  }
  if (params.size !== expected.length) fail(`${params.size} parameters, nnfc params lists ${expected.length}`);
  for (const e of expected) {
    const v = params.get(e.name);
    if (!v) fail(`parameter ${e.name} missing`);
    if (v.paramCount !== expected.length) fail(`param_count ${v.paramCount}`);
    let value = v.paramValue;
    if (e.type === 'int32') {
      const b = Buffer.alloc(4);
      b.writeFloatLE(v.paramValue);
      value = b.readInt32LE();
    }
    if (Math.abs(value - e.value) > 1e-5 * Math.max(1, Math.abs(e.value))) fail(`${e.name} = ${value}, nnfc params: ${e.value}`);
  }

  // A set and read-back: COM_OF_LOSS_T to 5 s. The offboard step streams setpoints by the wall clock;
  // at --speed 10 the vehicle's 1 s is 100 ms of it, which a loaded machine (ASan, parallel tests) can
  // stall this process for: the vehicle then failed over ("offboard setpoints lost").
  const set = new common.ParamSet();
  set.targetSystem = 1;
  set.targetComponent = 1;
  set.paramId = 'COM_OF_LOSS_T';
  set.paramValue = 5;
  set.paramType = 9;  // MAV_PARAM_TYPE_REAL32
  const isSet = (v) => v.paramId === 'COM_OF_LOSS_T' && v.paramValue === 5;
  const echo = waitFor('PARAM_VALUE', isSet, 3, 'PARAM_SET COM_OF_LOSS_T 5');
  send(set);
  await echo;
  const read = new common.ParamRequestRead();
  read.targetSystem = 1;
  read.targetComponent = 1;
  read.paramId = 'COM_OF_LOSS_T';
  read.paramIndex = -1;
  const readBack = waitFor('PARAM_VALUE', isSet, 3, 'PARAM_REQUEST_READ COM_OF_LOSS_T');
  send(read);
  await readBack;

  // What QGroundControl asks first: the autopilot's version and capabilities, the protocol version
  // (unanswered it falls back to MAVLink 1), the mission, fence and rally lists (empty).
  latest.delete('AUTOPILOT_VERSION');
  const version = waitFor('AUTOPILOT_VERSION', () => true, 3, 'AUTOPILOT_VERSION');
  await command(512, [148], 0, 'REQUEST_MESSAGE AUTOPILOT_VERSION');
  const caps = BigInt((await version).capabilities);
  for (const [bit, name] of [[8192n, 'MAVLINK2'], [2n, 'PARAM_FLOAT'], [16n, 'PARAM_ENCODE_BYTEWISE']]) {
    if ((caps & bit) === 0n) fail(`AUTOPILOT_VERSION: capability ${name} not set (${caps})`);
  }
  await command(520, [1], 0, 'REQUEST_AUTOPILOT_CAPABILITIES');
  await command(512, [PROTOCOL_VERSION_ID], 0, 'REQUEST_MESSAGE PROTOCOL_VERSION');
  await until(() => protocolVersion !== null, 3, 'PROTOCOL_VERSION');
  if (protocolVersion.version !== 200 || protocolVersion.max !== 200) fail(`PROTOCOL_VERSION ${JSON.stringify(protocolVersion)}`);
  await waitFor('AVAILABLE_MODES_MONITOR', () => true, 3, 'AVAILABLE_MODES_MONITOR');
  for (const type of [0, 1, 2]) {
    const r = new common.MissionRequestList();
    r.targetSystem = 1;
    r.targetComponent = 1;
    r.missionType = type;
    const got = waitFor('MISSION_COUNT', (c) => c.missionType === type, 3, `MISSION_COUNT of type ${type}`);
    send(r);
    if ((await got).count !== 0) fail(`mission type ${type}: count is not 0`);
  }

  // Modes by name.
  availableModes.clear();
  await command(512, [435, 0], 0, 'REQUEST_MESSAGE AVAILABLE_MODES');
  await until(() => availableModes.size > 0 && availableModes.size === [...availableModes.values()][0].numberModes,
    5, 'every AVAILABLE_MODES');
  const modes = [...availableModes.values()];
  const neural = modes.find((m) => m.modeName.replace(/\0.*$/, '') === 'neural');
  if (!neural || (neural.customMode >>> 0) !== NEURAL) fail('AVAILABLE_MODES: no "neural" as AUTO.EXTERNAL1');
  // standard_mode as node-mavlink's MAV_STANDARD_MODE names it; each custom_mode listed once (descend,
  // reported as AUTO.LAND like PX4's Descend, is not listed, as PX4 lists none).
  const byName = new Map(modes.map((m) => [m.modeName.replace(/\0.*$/, ''), m]));
  const wantStandard = { position: 'POSITION_HOLD', takeoff: 'TAKEOFF', land: 'LAND', neural: 'NON_STANDARD' };
  for (const [name, std] of Object.entries(wantStandard)) {
    const m = byName.get(name);
    if (!m || m.standardMode !== common.MavStandardMode[std]) {
      fail(`AVAILABLE_MODES ${name}: standard_mode ${m && m.standardMode}, MAVLink's ${std} is ${common.MavStandardMode[std]}`);
    }
  }
  if (byName.has('descend')) fail('AVAILABLE_MODES lists descend (AUTO.LAND twice)');
  if (new Set(modes.map((m) => m.customMode >>> 0)).size !== modes.length) fail('AVAILABLE_MODES: a custom_mode twice');

  // A refusal: the neural mode while disarmed.
  const ntext = texts.length;
  await command(176, [1, 4, 11], 2, 'DO_SET_MODE neural while disarmed');
  await until(() => texts.length > ntext, 2, 'STATUSTEXT of the refusal');

  if (garbage) sendGarbage(100);
  await command(400, [1], 0, 'arm');
  await waitFor('HEARTBEAT', (h) => (h.baseMode & 128) !== 0, 3, 'armed heartbeat');
  await command(22, [0, 0, 0, NaN, NaN, NaN, HOME_AMSL + 2], 0, 'takeoff to 2 m');
  await waitFor('GLOBAL_POSITION_INT', (g) => g.relativeAlt > 1800, 10, 'altitude rising to 2 m');
  if (!seenModes.has(AUTO_TAKEOFF)) fail('no heartbeat in AUTO.TAKEOFF');
  await waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === POSCTL, 10, 'back in position mode');
  await checkHoverTelemetry();
  if (garbage) sendGarbage(100);

  // A new policy without a restart, and a corrupted one refused (the good one stays).
  const good = fs.readFileSync(POLICY);
  const goodSha = crypto.createHash('sha256').update(good).digest('hex');
  await upload('policy.tflite', good);
  let ntexts = texts.length;
  await command(31010, [], 0, 'switch to the uploaded policy');
  await until(() => texts.slice(ntexts).some((t) => t.startsWith(`policy switched: policy.tflite, sha256 ${goodSha.slice(0, 16)}`)),
    2, () => `STATUSTEXT of the switch (sha256 ${goodSha.slice(0, 16)}; got ${JSON.stringify(texts.slice(ntexts))})`);
  const bad = Buffer.from(good);
  bad.write('XXXX', 4);  // the FlatBuffers file identifier (TFL3)
  await upload('corrupt.tflite', bad);
  ntexts = texts.length;
  await command(31010, [], 2, 'switch to a corrupted policy');
  await until(() => texts.slice(ntexts).some((t) => t.startsWith('policy switch refused: corrupt.tflite: ')), 2,
    () => `STATUSTEXT of the refusal (got ${JSON.stringify(texts.slice(ntexts))})`);

  await command(176, [1, 4, 11], 0, 'DO_SET_MODE neural');
  await waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === NEURAL, 3, 'heartbeat in the neural mode');
  await until(() => latest.has('CURRENT_MODE') && (latest.get('CURRENT_MODE').customMode >>> 0) === NEURAL, 3,
    'CURRENT_MODE neural');

  // Offboard: a 1 m step north, position setpoints at 50 Hz of wall clock (5 Hz of the vehicle's time at
  // --speed 10, well within COM_OF_LOSS_T).
  const start = latest.get('LOCAL_POSITION_NED');
  const sp = new common.SetPositionTargetLocalNed();
  sp.targetSystem = 1;
  sp.targetComponent = 1;
  sp.coordinateFrame = 1;
  sp.typeMask = 0x0df8;  // position and yaw
  sp.x = start.x + 1;
  sp.y = start.y;
  sp.z = -2;
  sp.yaw = 0;
  const streamer = setInterval(() => send(sp), 20);
  send(sp);
  await command(176, [1, 6, 0], 0, 'DO_SET_MODE offboard');
  await waitFor('LOCAL_POSITION_NED', (l) => Math.abs(l.x - sp.x) < 0.05 && Math.abs(l.y - sp.y) < 0.05 &&
    Math.abs(l.z - sp.z) < 0.05, 15, '1 m offboard step within 5 cm');
  clearInterval(streamer);
  if ((latest.get('HEARTBEAT').customMode >>> 0) !== OFFBOARD) fail('not in offboard during the step');

  await command(21, [], 0, 'land');
  await waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === AUTO_LAND, 3, 'AUTO.LAND');
  await waitFor('HEARTBEAT', (h) => (h.baseMode & 128) === 0, 30, 'landed and disarmed');
  child.kill('SIGINT');
  await new Promise((resolve) => (child.exitCode !== null ? resolve() : child.on('exit', resolve)));
  const nlogs = await checkUlog(goodSha);
  console.log(`ok: ${heartbeats} heartbeats, ${params.size} parameters, ${modes.length} modes, ` +
    `max altitude ${maxAlt.toFixed(2)} m, ${texts.length} status texts, ${nlogs} ULog strings, ${reRequested} parameters re-requested, ` +
    `${udpDrops()} datagrams dropped by the kernel${garbage ? ', 200 garbage datagrams' : ''}`);
  clearTimeout(watchdog);
  cleanup(0);
}

// Before the vehicle starts (a blocking call during the flight stops this ground station from reading).
const expected = JSON.parse(execFileSync(nnfc, ['params', '--json'], { encoding: 'utf8' }));
sock = dgram.createSocket('udp4');
junk = dgram.createSocket('udp4');
sock.on('message', (msg, rinfo) => {
  if (!vehicle) {
    vehicle = { address: rinfo.address, port: rinfo.port };
    flight().catch((e) => fail(e.stack || String(e)));
  }
  if (rinfo.port !== vehicle.port) fail(`datagram from port ${rinfo.port}, the vehicle sends from ${vehicle.port}`);
  input.write(msg);
});
junk.bind(0, '127.0.0.1');
sock.bind(0, '127.0.0.1', () => {
  const port = sock.address().port;
  child = spawn(nnfc, ['sitl', '--speed', '10', '--duration-s', '120', '--mavlink', `udp:127.0.0.1:${port}`,
    '--ulog', ulogFile],
    { stdio: ['ignore', 'inherit', 'inherit'] });
  child.on('exit', (code) => {
    if (code !== 0 && code !== null) fail(`nnfc sitl exited with ${code}`);
  });
});
