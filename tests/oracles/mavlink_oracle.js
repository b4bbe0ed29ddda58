#!/usr/bin/env node
// MAVLink 2 oracle: node-mavlink, an independent implementation, against nnfc's codec.
//   write DIR: frames of every message nnfc generates, with known field values, serialized by
//              node-mavlink into DIR/node_frames.bin and the values into DIR/node_values.txt
//              (random values, trailing zeros for truncation, all zeros, signed frames).
//   check DIR: parses DIR/nnfc_frames.bin (written by nnfc's encoder) with node-mavlink's splitter and
//              parser; every frame must be accepted, its header and fields equal DIR/nnfc_values.txt,
//              and node-mavlink serializing the same values must give the same bytes.
// Values file: "frame NAME MSGID SYSID COMPID SEQ SIGNATURE_HEX|-" then "FIELD V..." lines (a field may be
// called "frame": COMMAND_INT's), then "end";
// char arrays as byte codes padded to their length, 64-bit integers in decimal.
'use strict';
const fs = require('fs');
const path = require('path');
const { PassThrough } = require('stream');
const { minimal, standard, common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, MavLinkPacketSignature,
  MSG_ID_MAGIC_NUMBER } =
  require('node-mavlink');

const [mode, dir] = process.argv.slice(2);
if (!['write', 'check'].includes(mode) || !dir) {
  console.error('usage: mavlink_oracle.js write|check DIR');
  process.exit(2);
}
const byName = new Map();
const byId = new Map();
for (const d of [minimal, standard, common]) {
  for (const cls of Object.values(d.REGISTRY)) {
    if (!byName.has(cls.MSG_NAME)) { byName.set(cls.MSG_NAME, cls); byId.set(cls.MSG_ID, cls); }
  }
}
// The messages nnfc generates (tools/mavlink/generate_messages.js), read from the header
// line list there so the two lists cannot drift apart.
const genSource = fs.readFileSync(path.join(__dirname, '../../tools/mavlink/generate_messages.js'), 'utf8');
// Messages node-mavlink lacks (the generator's SUPPLEMENT, e.g. PROTOCOL_VERSION) it cannot write or
// read; mavlink_gcs.js checks those against the spec's CRC_EXTRA.
const NAMES = JSON.parse(genSource.match(/const WANTED = (\[[^\]]*\]);/)[1].replace(/'/g, '"').replace(/,\s*\]/, ']'))
  .filter((name) => byName.has(name));

let seed = 0x6e6e6663;
const rand = () => {  // mulberry32: deterministic values, same file every run
  seed = (seed + 0x6d2b79f5) | 0;
  let t = seed;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};
const INT_RANGE = { int8_t: [-128, 127], uint8_t: [0, 255], uint8_t_mavlink_version: [0, 255], char: [32, 126],
  int16_t: [-32768, 32767], uint16_t: [0, 65535], int32_t: [-2147483648, 2147483647], uint32_t: [0, 4294967295] };
const baseType = (f) => f.type.replace('[]', '');
const isArray = (f) => f.type.endsWith('[]');

function randomScalar(type) {
  if (type === 'float') return Math.fround((rand() - 0.5) * 2000);
  if (type === 'double') return (rand() - 0.5) * 1e7;
  if (type === 'uint64_t') return (BigInt(Math.floor(rand() * 2 ** 32)) << 32n) | BigInt(Math.floor(rand() * 2 ** 32));
  if (type === 'int64_t') return BigInt.asIntN(64, randomScalar('uint64_t'));
  const [lo, hi] = INT_RANGE[type];
  return lo + Math.floor(rand() * (hi - lo + 1));
}
const zeroScalar = (type) => (type.endsWith('64_t') ? 0n : 0);
function fieldValue(f, zero) {
  const t = baseType(f);
  if (t === 'char' && isArray(f)) {
    if (zero) return '';
    const n = 1 + Math.floor(rand() * f.length);
    let s = '';
    for (let i = 0; i < n; i++) s += String.fromCharCode(randomScalar('char'));
    return s;
  }
  if (isArray(f)) return Array.from({ length: f.length }, () => (zero ? zeroScalar(t) : randomScalar(t)));
  return zero ? zeroScalar(t) : randomScalar(t);
}
// A field's value as the tokens of the values file.
function tokens(f, v) {
  if (baseType(f) === 'char' && isArray(f)) {
    const codes = Array.from(v, (c) => c.charCodeAt(0));
    while (codes.length < f.length) codes.push(0);
    return codes.map(String);
  }
  if (baseType(f) === 'char') return [String(typeof v === 'string' ? v.charCodeAt(0) : v)];
  return (isArray(f) ? v : [v]).map((x) => x.toString());
}
const sameToken = (type, a, b) => {
  if (type === 'float') return Math.fround(Number(a)) === Math.fround(Number(b));
  if (type === 'double') return Number(a) === Number(b);
  return BigInt(a) === BigInt(b);
};

const key = MavLinkPacketSignature.key('nnfc oracle');  // both ways' signing key
if (mode === 'write') {
  const frames = [];
  const lines = [];
  let seq = 0;
  for (const name of NAMES) {
    const cls = byName.get(name);
    // random; trailing half zero (truncation); all zero (node-mavlink sends it with length 0); signed.
    const variants = ['random', 'tail_zero', 'zero', 'signed'];
    for (const variant of variants) {
      const msg = new cls();
      const half = Math.ceil(cls.FIELDS.length / 2);
      cls.FIELDS.forEach((f, i) => {
        msg[f.name] = fieldValue(f, variant === 'zero' || (variant === 'tail_zero' && i >= half));
      });
      const sysid = 1 + (seq % 250);
      const compid = 1 + ((seq * 7) % 200);
      const flags = variant === 'signed' ? MavLinkProtocolV2.IFLAG_SIGNED : 0;
      const protocol = new MavLinkProtocolV2(sysid, compid, flags);
      let buf = protocol.serialize(msg, seq % 256);
      let sig = '-';
      if (variant === 'signed') {
        // A fixed time keeps the file the same on every run.
        buf = protocol.sign(buf, 7, key, Date.UTC(2024, 0, 1));
        sig = buf.subarray(buf.length - 13).toString('hex');
      }
      frames.push(buf);
      lines.push(`frame ${name} ${cls.MSG_ID} ${sysid} ${compid} ${seq % 256} ${sig}`);
      for (const f of cls.FIELDS) lines.push(`${f.source} ${tokens(f, msg[f.name]).join(' ')}`);
      lines.push('end');
      seq++;
    }
  }
  fs.mkdirSync(dir, { recursive: true });
  fs.writeFileSync(path.join(dir, 'node_frames.bin'), Buffer.concat(frames));
  fs.writeFileSync(path.join(dir, 'node_values.txt'), lines.join('\n') + '\n');
  console.log(`node-mavlink wrote ${frames.length} frames of ${NAMES.length} messages`);
  process.exit(0);
}

// check
function readValues(file) {
  const out = [];
  let cur = null;
  for (const line of fs.readFileSync(file, 'utf8').split('\n')) {
    if (!line) continue;
    const t = line.split(' ');
    // Inside a record "frame" is a field (COMMAND_INT.frame), not a new record.
    if (!cur && t[0] === 'frame') {
      cur = { name: t[1], msgid: +t[2], sysid: +t[3], compid: +t[4], seq: +t[5], sig: t[6], fields: new Map() };
    } else if (cur && t[0] === 'end') {
      out.push(cur);
      cur = null;
    } else {
      cur.fields.set(t[0], t.slice(1));
    }
  }
  return out;
}
const expected = readValues(path.join(dir, 'nnfc_values.txt'));
const data = fs.readFileSync(path.join(dir, 'nnfc_frames.bin'));
const packets = [];
const input = new PassThrough();
// Messages node-mavlink's registry lacks: their CRC_EXTRA as the MAVLink spec publishes it, so that
// node-mavlink checks our frames' CRC; their fields are not compared (it cannot decode them).
const SPEC_ONLY = { 300: 217 };  // PROTOCOL_VERSION
const splitter = new MavLinkPacketSplitter({}, { magicNumbers: { ...MSG_ID_MAGIC_NUMBER, ...SPEC_ONLY } });
let crcErrors = 0;
splitter.onCrcError = () => crcErrors++;
input.pipe(splitter).pipe(new MavLinkPacketParser()).on('data', (p) => packets.push(p)).on('end', finish);
input.end(data);

function finish() {
  const errors = [];
  if (crcErrors) errors.push(`node-mavlink found ${crcErrors} CRC errors`);
  if (packets.length !== expected.length) errors.push(`node-mavlink parsed ${packets.length} frames, nnfc wrote ${expected.length}`);
  let offset = 0;
  let sameBytes = 0, signedOk = 0;
  packets.forEach((p, i) => {
    const e = expected[i];
    if (!e) return;
    const where = `frame ${i} (${e.name})`;
    const h = p.header;
    for (const k of ['msgid', 'sysid', 'compid', 'seq']) {
      if (h[k] !== e[k]) errors.push(`${where}: ${k} ${h[k]}, expected ${e[k]}`);
    }
    const cls = byId.get(h.msgid);
    if (!cls && SPEC_ONLY[h.msgid] !== undefined) {
      offset += p.buffer.length;  // its CRC passed with the spec's CRC_EXTRA; nothing more to compare
      return;
    }
    if (!cls) { errors.push(`${where}: node-mavlink does not know id ${h.msgid}`); return; }
    const msg = p.protocol.data(p.payload, cls);
    for (const f of cls.FIELDS) {
      const got = tokens(f, msg[f.name]);
      const want = e.fields.get(f.source) || [];
      if (got.length !== want.length || got.some((g, j) => !sameToken(baseType(f), g, want[j]))) {
        errors.push(`${where}.${f.source}: node-mavlink read ${got.join(',')}, nnfc wrote ${want.join(',')}`);
      }
    }
    const sig = p.signature ? p.buffer.subarray(p.buffer.length - 13).toString('hex') : '-';
    if (sig !== e.sig) errors.push(`${where}: signature ${sig}, expected ${e.sig}`);
    if (p.signature && !p.signature.matches(key)) errors.push(`${where}: nnfc's signature does not match the key`);
    if (p.signature) signedOk++;
    // The same values serialized by node-mavlink: byte for byte nnfc's frame (the one difference the
    // spec allows: node-mavlink truncates an all-zero payload to 0 bytes, MAVLink 2 keeps 1).
    const ours = data.subarray(offset, offset + p.buffer.length);
    offset += p.buffer.length;
    if (!p.signature) {
      const theirs = new MavLinkProtocolV2(h.sysid, h.compid).serialize(msg, h.seq);
      const allZero = ours.readUInt8(1) === 1 && ours.readUInt8(10) === 0 && theirs.readUInt8(1) === 0;
      if (!allZero && !theirs.equals(ours)) errors.push(`${where}: bytes differ from node-mavlink's\n ours ${ours.toString('hex')}\n node ${theirs.toString('hex')}`);
      else if (!allZero) sameBytes++;
    }
  });
  if (errors.length) {
    console.error(errors.slice(0, 40).join('\n'));
    console.error(`${errors.length} mismatches`);
    process.exit(1);
  }
  console.log(`node-mavlink accepted all ${packets.length} frames of nnfc's encoder (${signedOk} signed, verified with the key); ${sameBytes} byte-identical to its own`);
}
