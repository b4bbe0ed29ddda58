#!/usr/bin/env node
// MAVLink 2 signing against node-mavlink's (an independent implementation's) signatures:
//   mavlink_signing.js NNFC
// Starts `NNFC sitl --speed 10 --signing-key HEX` on 127.0.0.1 and checks: every frame the vehicle
// sends is signed, node-mavlink's MavLinkPacketSignature.matches() accepts it with the key, and its
// timestamps rise; a COMMAND_LONG signed by node-mavlink with the key is accepted, an unsigned one and
// one signed with another key are refused (COMMAND_ACK denied, STATUSTEXT saying why), a replayed
// signed frame is refused; a signed PARAM_SET is applied. Exits 0 on success, 1 with the failed check.
'use strict';
const dgram = require('dgram');
const { spawn } = require('child_process');
const { PassThrough } = require('stream');
const { makeWaiters } = require('./mavlink_waiters');
const { minimal, common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, MavLinkPacketSignature } =
  require('node-mavlink');

const nnfc = process.argv[2];
if (!nnfc) {
  console.error('usage: mavlink_signing.js NNFC');
  process.exit(2);
}
const REG = { ...minimal.REGISTRY, ...common.REGISTRY };
const key = MavLinkPacketSignature.key('nnfc signing test');
const wrongKey = MavLinkPacketSignature.key('not the key');

let child = null, sock = null;
const texts = [];
const fail = (what) => {
  console.error(`FAIL: ${what}`);
  if (texts.length) console.error(`  last STATUSTEXTs: ${texts.slice(-3).map((t) => JSON.stringify(t)).join(', ')}`);
  cleanup(1);
};
function cleanup(code) {
  if (child && child.exitCode === null) child.kill('SIGINT');
  if (sock) sock.close();
  process.exit(code);
}
setTimeout(() => fail('timed out (40 s wall clock)'), 40000);

let vehicle = null, framesIn = 0, badSig = 0, unsignedIn = 0, lastTs = -1, tsNotRising = 0;
const waiters = makeWaiters((why) => fail(why));
const input = new PassThrough();
input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser()).on('data', (p) => {
  ++framesIn;
  if (!p.signature) ++unsignedIn;
  else {
    if (!p.signature.matches(key)) ++badSig;
    if (p.signature.timestamp <= lastTs) ++tsNotRising;
    lastTs = p.signature.timestamp;
  }
  const cls = REG[p.header.msgid];
  if (!cls) return;
  const m = p.protocol.data(p.payload, cls);
  if (cls.MSG_NAME === 'STATUSTEXT') texts.push(m.text.replace(/\0.*$/s, ''));
  waiters.deliver(cls.MSG_NAME, m);
});
const waitFor = waiters.waitFor;

const proto = new MavLinkProtocolV2(255, 190);
const signedProto = new MavLinkProtocolV2(255, 190, MavLinkProtocolV2.IFLAG_SIGNED);  // flag set before the CRC
let seq = 0, signMs = Date.now();
// node-mavlink's own signing; its timestamps have 1 ms steps, so each frame gets a later millisecond.
function frame(msg, signKey) {
  if (!signKey) return proto.serialize(msg, seq++ % 256);
  signMs = Math.max(signMs + 1, Date.now());
  return signedProto.sign(signedProto.serialize(msg, seq++ % 256), 3, signKey, signMs);
}
const sendRaw = (buf) => sock.send(buf, vehicle.port, vehicle.address);
function commandLong(cmd, p1) {
  const c = new common.CommandLong();
  c.targetSystem = 1;
  c.targetComponent = 1;
  c.command = cmd;
  c._param1 = p1;
  return c;
}
async function expectAck(buf, cmd, result, what) {
  const got = waitFor('COMMAND_ACK', (a) => a.command === cmd, 5, what);
  sendRaw(buf);
  const a = await got;
  if (a.result !== result) fail(`${what}: COMMAND_ACK result ${a.result}, expected ${result}`);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function expectText(text, what) {
  for (let i = 0; i < 50 && !texts.includes(text); ++i) await sleep(20);
  if (!texts.includes(text)) fail(`${what}: no STATUSTEXT "${text}"`);
}

async function main() {
  await waitFor('HEARTBEAT', () => true, 10, 'vehicle start');
  await expectAck(frame(commandLong(400, 1)), 400, 2, 'unsigned arm');
  await expectText('COMMAND_LONG refused: unsigned', 'unsigned arm');
  await sleep(300);  // the refusal texts come at most once a second of vehicle time
  await expectAck(frame(commandLong(400, 1), wrongKey), 400, 2, 'arm signed with another key');
  await expectText('COMMAND_LONG refused: wrong signature', 'arm signed with another key');
  const signedArm = frame(commandLong(400, 1), key);
  await expectAck(signedArm, 400, 0, 'signed arm');
  await waitFor('HEARTBEAT', (h) => (h.baseMode & 128) !== 0, 5, 'armed after the signed arm');
  await expectAck(frame(commandLong(400, 0), key), 400, 0, 'signed disarm');
  await sleep(300);
  await expectAck(signedArm, 400, 2, 'replayed signed arm');
  await expectText('COMMAND_LONG refused: replayed or old timestamp', 'replayed signed arm');
  const s = new common.ParamSet();
  s.targetSystem = 1;
  s.targetComponent = 1;
  s.paramId = 'MIS_TAKEOFF_ALT';
  s.paramValue = 3.25;
  s.paramType = 9;
  const got = waitFor('PARAM_VALUE', (v) => v.paramId === 'MIS_TAKEOFF_ALT', 5, 'signed PARAM_SET');
  sendRaw(frame(s, key));
  const v = await got;
  if (Math.abs(v.paramValue - 3.25) > 1e-6) fail(`signed PARAM_SET: value ${v.paramValue}, expected 3.25`);
  await waitFor('HEARTBEAT', () => true, 5, 'heartbeats after the commands');
  if (framesIn < 50) fail(`only ${framesIn} frames from the vehicle`);
  if (unsignedIn || badSig || tsNotRising)
    fail(`of ${framesIn} frames: ${unsignedIn} unsigned, ${badSig} not matching the key, ${tsNotRising} timestamps not rising`);
  console.log(`ok: ${framesIn} vehicle frames signed and verified by node-mavlink; signed commands accepted, ` +
              'unsigned, wrong-key and replayed ones refused');
  cleanup(0);
}

sock = dgram.createSocket('udp4');
sock.on('message', (msg, rinfo) => {
  if (!vehicle) {
    vehicle = { address: rinfo.address, port: rinfo.port };
    main().catch((e) => fail(e.stack || String(e)));
  }
  input.write(msg);
});
sock.bind(0, '127.0.0.1', () => {
  child = spawn(nnfc, ['sitl', '--speed', '10', '--duration-s', '300', '--mavlink', `udp:127.0.0.1:${sock.address().port}`,
                       '--signing-key', key.toString('hex')], { stdio: ['ignore', 'inherit', 'inherit'] });
  child.on('exit', (code) => { if (code !== null && code !== 0) fail(`nnfc sitl exited with ${code}`); });
});
