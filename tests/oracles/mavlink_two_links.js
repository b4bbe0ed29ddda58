#!/usr/bin/env node
// Two ground stations written with node-mavlink against one `nnfc sitl` vehicle, as PX4's SITL is used
// with QGroundControl on its GCS link and a MAVSDK/MAVROS script on its API/offboard link at once:
//   mavlink_two_links.js NNFC
// Two loopback sockets on free ports; `NNFC sitl --speed 10 --mavlink udp:127.0.0.1:GCS --mavlink
// udp:127.0.0.1:API,mode=onboard`. Checks: heartbeats on both links, each from its own port, each link's
// sequence numbers its own (no gaps on loopback unless the kernel dropped datagrams); the API link streams
// at PX4's onboard rates (SYS_STATUS 5 Hz against the ground station's 1 Hz); a parameter set from the
// ground station and read from the API link; arm, takeoff and offboard commanded from the API link,
// acknowledged only there, while the ground station watches the mode and the position; a 1 m offboard
// step from the API link reached within 5 cm as the ground station's LOCAL_POSITION_NED says;
// COM_OBL_RC_ACT set to 4 (land) from the API link, its setpoints stopped: the ground station sees the
// vehicle land (AUTO.LAND, a failsafe STATUSTEXT) and disarm. Exits 0 on success, 1 with the failed check.
'use strict';
const dgram = require('dgram');
const fs = require('fs');
const { spawn } = require('child_process');
const { PassThrough } = require('stream');
const { makeWaiters } = require('./mavlink_waiters');
const { minimal, common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser } = require('node-mavlink');

const nnfc = process.argv[2];
if (!nnfc) {
  console.error('usage: mavlink_two_links.js NNFC');
  process.exit(2);
}
const REG = { ...minimal.REGISTRY, ...common.REGISTRY };
const POSCTL = 3 << 16, OFFBOARD = 6 << 16, AUTO_LAND = ((4 << 16) | (6 << 24)) >>> 0;
const HOME_AMSL = 488;

let child = null;
const stations = [];
const fail = (what) => {
  console.error(`FAIL: ${what}`);
  for (const s of stations) if (s.texts.length) console.error(`  ${s.name} STATUSTEXTs: ${JSON.stringify(s.texts.slice(-4))}`);
  cleanup(1);
};
function cleanup(code) {
  if (child && child.exitCode === null) child.kill('SIGINT');
  for (const s of stations) s.sock.close();
  process.exit(code);
}
const watchdog = setTimeout(() => fail('timed out (90 s wall clock)'), 90000);
const sleep = (s) => new Promise((r) => setTimeout(r, s * 1000));
function until(pred, seconds, what) {
  return new Promise((resolve) => {
    const t0 = Date.now();
    const poll = () => {
      if (pred()) return resolve();
      if (Date.now() - t0 > seconds * 1000) return fail(`${typeof what === 'function' ? what() : what}: not within ${seconds} s`);
      setTimeout(poll, 10);
    };
    poll();
  });
}
// Datagrams the kernel dropped on a socket (the last column of /proc/net/udp; 0 where it is not there).
function udpDrops(sock) {
  try {
    const port = sock.address().port.toString(16).toUpperCase().padStart(4, '0');
    for (const line of fs.readFileSync('/proc/net/udp', 'utf8').split('\n').slice(1)) {
      const f = line.trim().split(/\s+/);
      if (f.length > 12 && f[1].endsWith(`:${port}`)) return Number(f[f.length - 1]);
    }
  } catch (e) { /* not Linux */ }
  return 0;
}

// One ground station: its socket, the vehicle's address as it heard it, what it received.
function station(name, sysid) {
  const s = {
    name, sock: dgram.createSocket('udp4'), vehicle: null, latest: new Map(), counts: new Map(), texts: [],
    textIds: new Map(), lastSeq: -1, gaps: 0, frames: 0, proto: new MavLinkProtocolV2(sysid, 190), seq: 0,
  };
  s.waiters = makeWaiters(fail);
  const input = new PassThrough();
  input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser()).on('data', (p) => {
    ++s.frames;
    if (s.lastSeq >= 0 && p.header.seq !== ((s.lastSeq + 1) & 0xff)) ++s.gaps;
    s.lastSeq = p.header.seq;
    const cls = REG[p.header.msgid];
    if (!cls) return;
    const m = p.protocol.data(p.payload, cls);
    s.latest.set(cls.MSG_NAME, m);
    s.counts.set(cls.MSG_NAME, (s.counts.get(cls.MSG_NAME) || 0) + 1);
    if (cls.MSG_NAME === 'STATUSTEXT') {
      const text = m.text.replace(/\0.*$/s, '');
      if (m.id && m.chunkSeq > 0 && s.textIds.get(m.id) === s.texts.length - 1) s.texts[s.texts.length - 1] += text;
      else s.texts.push(text);
      if (m.id) s.textIds.set(m.id, s.texts.length - 1);
    }
    s.waiters.deliver(cls.MSG_NAME, m);
  });
  s.sock.on('message', (msg, rinfo) => {
    if (!s.vehicle) s.vehicle = { address: rinfo.address, port: rinfo.port };
    if (rinfo.port !== s.vehicle.port) fail(`${name}: datagram from port ${rinfo.port}, the vehicle sends from ${s.vehicle.port}`);
    input.write(msg);
  });
  s.send = (msg) => s.sock.send(s.proto.serialize(msg, s.seq++ % 256), s.vehicle.port, s.vehicle.address);
  s.waitFor = (n, pred, seconds, what) => s.waiters.waitFor(n, pred, seconds, `${name}: ${what}`);
  s.command = async (cmd, p = [], expect = 0, what = `command ${cmd}`) => {
    const c = new common.CommandLong();
    c.targetSystem = 1;
    c.targetComponent = 1;
    c.command = cmd;
    for (let i = 0; i < 7; ++i) c[`_param${i + 1}`] = p[i] === undefined ? 0 : p[i];
    const got = s.waitFor('COMMAND_ACK', (a) => a.command === cmd, 5, what);
    s.send(c);
    const a = await got;
    if (a.result !== expect) fail(`${name}: ${what}: result ${a.result}, expected ${expect} (${s.texts.slice(-1)[0] || ''})`);
    if (a.targetSystem !== sysid) fail(`${name}: ${what}: COMMAND_ACK to system ${a.targetSystem}, not ${sysid}`);
  };
  s.setParam = (id, value, int32) => {
    const m = new common.ParamSet();
    m.targetSystem = 1;
    m.targetComponent = 1;
    m.paramId = id;
    if (int32) {
      const b = Buffer.alloc(4);
      b.writeInt32LE(value);
      m.paramValue = b.readFloatLE();
      m.paramType = 6;  // MAV_PARAM_TYPE_INT32, its bytes in the float (PX4's encoding)
    } else {
      m.paramValue = value;
      m.paramType = 9;
    }
    s.send(m);
  };
  stations.push(s);
  return s;
}

const gcs = station('ground station', 255);  // QGroundControl's system id
const api = station('API', 245);             // MAVSDK's

async function flight() {
  await until(() => gcs.vehicle && api.vehicle, 15, 'heartbeats on both links');
  await gcs.waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === POSCTL, 3, 'heartbeat');
  await api.waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === POSCTL, 3, 'heartbeat');
  if (gcs.vehicle.port === api.vehicle.port) fail('both links send from one port');

  // PX4's onboard rates on the API link: SYS_STATUS 5 Hz there, 1 Hz to the ground station.
  const c0 = [gcs.counts.get('SYS_STATUS') || 0, api.counts.get('SYS_STATUS') || 0];
  const gps0 = [gcs.counts.get('GLOBAL_POSITION_INT') || 0, api.counts.get('GLOBAL_POSITION_INT') || 0];
  await sleep(1.5);  // ~15 s of the vehicle's time
  const nSys = [gcs.counts.get('SYS_STATUS') - c0[0], api.counts.get('SYS_STATUS') - c0[1]];
  const nGps = [gcs.counts.get('GLOBAL_POSITION_INT') - gps0[0], api.counts.get('GLOBAL_POSITION_INT') - gps0[1]];
  if (!(nSys[0] >= 2 && nSys[1] >= 3 * nSys[0])) fail(`SYS_STATUS: ${nSys[0]} to the ground station, ${nSys[1]} on the API link (5 Hz vs 1 Hz)`);
  if (!(nGps[1] >= 3 * nGps[0])) fail(`GLOBAL_POSITION_INT: ${nGps[0]} vs ${nGps[1]} on the API link (50 Hz vs 10 Hz)`);

  // A parameter set from the ground station, read from the API link. COM_OF_LOSS_T 5 s: setpoints go by
  // the wall clock; at --speed 10 a stalled test process must not look like lost setpoints.
  const isSet = (v) => v.paramId === 'COM_OF_LOSS_T' && v.paramValue === 5;
  const echo = gcs.waitFor('PARAM_VALUE', isSet, 3, 'PARAM_SET COM_OF_LOSS_T 5');
  gcs.setParam('COM_OF_LOSS_T', 5, false);
  await echo;
  const read = new common.ParamRequestRead();
  read.targetSystem = 1;
  read.targetComponent = 1;
  read.paramId = 'COM_OF_LOSS_T';
  read.paramIndex = -1;
  const readBack = api.waitFor('PARAM_VALUE', isSet, 3, 'PARAM_REQUEST_READ COM_OF_LOSS_T');
  api.send(read);
  await readBack;

  // Commands from the API link, acknowledged there only; the ground station watches.
  const gcsAcks = gcs.counts.get('COMMAND_ACK') || 0;
  await api.command(400, [1], 0, 'arm');
  await gcs.waitFor('HEARTBEAT', (h) => (h.baseMode & 128) !== 0, 3, 'armed heartbeat');
  await api.command(22, [0, 0, 0, NaN, NaN, NaN, HOME_AMSL + 2], 0, 'takeoff to 2 m');
  await gcs.waitFor('GLOBAL_POSITION_INT', (g) => g.relativeAlt > 1800, 10, 'altitude rising to 2 m');
  await gcs.waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === POSCTL, 10, 'back in position mode');

  // A 1 m offboard step from the API link (50 Hz of wall clock), reached as the ground station sees it.
  const start = gcs.latest.get('LOCAL_POSITION_NED');
  const sp = new common.SetPositionTargetLocalNed();
  sp.targetSystem = 1;
  sp.targetComponent = 1;
  sp.coordinateFrame = 1;
  sp.typeMask = 0x0df8;
  sp.x = start.x + 1;
  sp.y = start.y;
  sp.z = -2;
  sp.yaw = 0;
  const streamer = setInterval(() => api.send(sp), 20);
  api.send(sp);
  await api.command(176, [1, 6, 0], 0, 'DO_SET_MODE offboard');
  await gcs.waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === OFFBOARD, 3, 'heartbeat in offboard');
  await gcs.waitFor('LOCAL_POSITION_NED', (l) => Math.abs(l.x - sp.x) < 0.05 && Math.abs(l.y - sp.y) < 0.05 &&
    Math.abs(l.z - sp.z) < 0.05, 15, '1 m offboard step within 5 cm');
  if ((gcs.counts.get('COMMAND_ACK') || 0) !== gcsAcks) fail('the API link\'s COMMAND_ACKs reached the ground station');

  // COM_OBL_RC_ACT 4 (land) from the API link, then its setpoints stop: the ground station sees the landing.
  const obl = api.waitFor('PARAM_VALUE', (v) => v.paramId === 'COM_OBL_RC_ACT', 3, 'PARAM_SET COM_OBL_RC_ACT 4');
  api.setParam('COM_OBL_RC_ACT', 4, true);
  const v = await obl;
  const b = Buffer.alloc(4);
  b.writeFloatLE(v.paramValue);
  if (b.readInt32LE() !== 4) fail(`COM_OBL_RC_ACT echoed as ${b.readInt32LE()}`);
  clearInterval(streamer);
  await gcs.waitFor('HEARTBEAT', (h) => (h.customMode >>> 0) === AUTO_LAND, 10, 'AUTO.LAND after the setpoints stopped');
  await until(() => gcs.texts.some((t) => t.includes('offboard setpoints lost')), 3, 'failsafe STATUSTEXT to the ground station');
  await gcs.waitFor('HEARTBEAT', (h) => (h.baseMode & 128) === 0, 30, 'landed and disarmed');

  for (const s of stations) {
    const drops = udpDrops(s.sock);
    if (s.gaps > 0 && drops === 0) fail(`${s.name}: ${s.gaps} sequence gaps in ${s.frames} frames, none dropped by the kernel`);
  }
  child.kill('SIGINT');
  await new Promise((resolve) => (child.exitCode !== null ? resolve() : child.on('exit', resolve)));
  console.log(`ok: ground station ${gcs.frames} frames (${gcs.gaps} gaps), API ${api.frames} frames (${api.gaps} gaps); ` +
    `SYS_STATUS ${nSys[0]} vs ${nSys[1]}, GLOBAL_POSITION_INT ${nGps[0]} vs ${nGps[1]} in 1.5 s`);
  clearTimeout(watchdog);
  cleanup(0);
}

let bound = 0;
for (const s of stations) {
  s.sock.bind(0, '127.0.0.1', () => {
    if (++bound < stations.length) return;
    child = spawn(nnfc, ['sitl', '--speed', '10', '--duration-s', '300', '--mavlink', `udp:127.0.0.1:${gcs.sock.address().port}`,
      '--mavlink', `udp:127.0.0.1:${api.sock.address().port},mode=onboard`], { stdio: ['ignore', 'inherit', 'inherit'] });
    child.on('exit', (code) => { if (code !== 0 && code !== null) fail(`nnfc sitl exited with ${code}`); });
    flight().catch((e) => fail(e.stack || String(e)));
  });
}
