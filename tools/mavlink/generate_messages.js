#!/usr/bin/env node
// Writes the C++ header of the MAVLink messages the firmware speaks (ids, CRC_EXTRA, payload lengths,
// typed structs with pack/unpack, and the few enum values it uses) from node-mavlink's registry, so no layout or CRC_EXTRA is typed by
// hand. Run on the build host by CMake (cmake/nnfc_mavlink_messages.cmake) at build time:
//   node generate_messages.js <node_modules dir> <output header>
'use strict';
const fs = require('fs');
const path = require('path');

const [nodeModules, output] = process.argv.slice(2);
if (!nodeModules || !output) {
  console.error('usage: generate_messages.js <node_modules dir> <output header>');
  process.exit(2);
}
const mavlink = require(path.join(path.resolve(nodeModules), 'node-mavlink'));
const version = (pkg) => JSON.parse(fs.readFileSync(path.join(nodeModules, pkg, 'package.json'))).version;

// What a PX4 ground station and the rest of issue 14 need; ODOMETRY: the external pose in HITL (issue 16);
// EXTENDED_SYS_STATE, HOME_POSITION, MESSAGE_INTERVAL, COMMAND_INT: what QGroundControl and MAVSDK expect.
const WANTED = [
  'HEARTBEAT', 'SYS_STATUS', 'ATTITUDE_QUATERNION', 'LOCAL_POSITION_NED', 'GLOBAL_POSITION_INT', 'ALTITUDE',
  'ACTUATOR_OUTPUT_STATUS', 'STATUSTEXT', 'COMMAND_LONG', 'COMMAND_ACK', 'PARAM_REQUEST_LIST',
  'PARAM_REQUEST_READ', 'PARAM_SET', 'PARAM_VALUE', 'AVAILABLE_MODES', 'CURRENT_MODE',
  'SET_POSITION_TARGET_LOCAL_NED', 'FILE_TRANSFER_PROTOCOL', 'HIL_SENSOR', 'HIL_STATE_QUATERNION',
  'HIL_ACTUATOR_CONTROLS', 'AUTOPILOT_VERSION', 'PROTOCOL_VERSION', 'AVAILABLE_MODES_MONITOR',
  'MISSION_REQUEST_LIST', 'MISSION_COUNT', 'ODOMETRY', 'SETUP_SIGNING', 'EXTENDED_SYS_STATE', 'HOME_POSITION',
  'MESSAGE_INTERVAL', 'COMMAND_INT', 'SERVO_OUTPUT_RAW', 'VFR_HUD', 'BATTERY_STATUS',
];

// The dialects nest (common includes standard includes minimal); earlier ones win for names seen twice.
const byName = new Map();
for (const dialect of [mavlink.minimal, mavlink.standard, mavlink.common]) {
  for (const cls of Object.values(dialect.REGISTRY)) {
    if (!byName.has(cls.MSG_NAME)) byName.set(cls.MSG_NAME, cls);
  }
}

// CRC_EXTRA as the MAVLink spec defines it (serialization guide): CRC-16/MCRF4XX over "NAME " and, for
// each base field in wire order, "type name " (and the array length as one byte), folded to 8 bits.
function crcExtra(name, fields) {
  let b = Buffer.from(`${name} `);
  for (const f of fields.filter((x) => !x.extension)) {
    const t = f.type.replace('[]', '').replace('uint8_t_mavlink_version', 'uint8_t');
    b = Buffer.concat([b, Buffer.from(`${t} ${f.source} `)]);
    if (f.length) b = Buffer.concat([b, Buffer.from([f.length])]);
  }
  const crc = mavlink.x25crc(b);
  return (crc & 0xff) ^ (crc >> 8);
}

// Messages node-mavlink's registry lacks: fields as the MAVLink XML defines them (wire order: by size,
// largest first), CRC_EXTRA computed by crcExtra() and checked against the value the spec publishes.
const SUPPLEMENT = {
  // minimal.xml, id 300 (QGroundControl asks for it on connection; without an answer it falls back to
  // MAVLink 1, which this firmware does not speak).
  PROTOCOL_VERSION: { id: 300, publishedCrcExtra: 217, fields: [
    ['uint16_t', 'version'], ['uint16_t', 'min_version'], ['uint16_t', 'max_version'],
    ['uint8_t[]', 'spec_version_hash', 8], ['uint8_t[]', 'library_version_hash', 8]] },
};
const SIZES = { uint8_t: 1, int8_t: 1, char: 1, uint16_t: 2, int16_t: 2, uint32_t: 4, int32_t: 4, float: 4,
  uint64_t: 8, int64_t: 8, double: 8 };
for (const [name, def] of Object.entries(SUPPLEMENT)) {
  if (byName.has(name)) fail(`${name} is in node-mavlink's registry now: drop it from SUPPLEMENT`);
  let offset = 0;
  const fields = def.fields.map(([type, source, length = 0]) => {
    const f = { type, source, length, offset, extension: false };
    offset += SIZES[type.replace('[]', '')] * (length || 1);
    return f;
  });
  const crc = crcExtra(name, fields);
  if (crc !== def.publishedCrcExtra) fail(`${name}: CRC_EXTRA ${crc}, the spec publishes ${def.publishedCrcExtra}`);
  byName.set(name, { MSG_NAME: name, MSG_ID: def.id, MAGIC_NUMBER: crc, PAYLOAD_LENGTH: offset, FIELDS: fields });
}

const CTYPES = {
  char: ['char', 1], int8_t: ['int8_t', 1], uint8_t: ['uint8_t', 1], uint8_t_mavlink_version: ['uint8_t', 1],
  int16_t: ['int16_t', 2], uint16_t: ['uint16_t', 2], int32_t: ['int32_t', 4], uint32_t: ['uint32_t', 4],
  int64_t: ['int64_t', 8], uint64_t: ['uint64_t', 8], float: ['float', 4], double: ['double', 8],
};
const KEYWORDS = new Set(['default', 'register', 'delete', 'new', 'class', 'union', 'struct', 'int',
  'float', 'double', 'char', 'long', 'short', 'signed', 'unsigned', 'switch', 'case', 'for', 'while', 'do',
  'if', 'else', 'return', 'this', 'template', 'typename', 'namespace', 'operator', 'private', 'public']);

const camel = (s) => s.toLowerCase().split('_').map((w) => w[0].toUpperCase() + w.slice(1)).join('');
const fail = (msg) => { console.error(`generate_messages.js: ${msg}`); process.exit(1); };

const messages = WANTED.map((name) => {
  const cls = byName.get(name);
  if (!cls) fail(`${name} is not in node-mavlink's registry`);
  let offset = 0;
  let minLength = -1;
  const fields = cls.FIELDS.map((f) => {
    const base = f.type.replace('[]', '');
    const ct = CTYPES[base];
    if (!ct) fail(`${name}.${f.source}: unknown type ${f.type}`);
    const count = f.type.endsWith('[]') ? f.length : 1;
    if (f.type.endsWith('[]') !== (f.length > 0)) fail(`${name}.${f.source}: array length ${f.length} for ${f.type}`);
    // Wire order is the registry's order; its offsets must agree with the sizes (a layout check).
    if (f.offset !== offset) fail(`${name}.${f.source}: offset ${f.offset}, expected ${offset}`);
    if (f.extension && minLength < 0) minLength = offset;
    if (!f.extension && minLength >= 0) fail(`${name}.${f.source}: base field after an extension`);
    offset += ct[1] * count;
    const cname = KEYWORDS.has(f.source) ? `${f.source}_` : f.source;
    return { name: f.source, cname, ctype: ct[0], size: ct[1], count, offset: f.offset, extension: f.extension };
  });
  if (offset !== cls.PAYLOAD_LENGTH) fail(`${name}: fields make ${offset} bytes, PAYLOAD_LENGTH ${cls.PAYLOAD_LENGTH}`);
  if (crcExtra(name, cls.FIELDS) !== cls.MAGIC_NUMBER) fail(`${name}: CRC_EXTRA ${cls.MAGIC_NUMBER} is not the spec's`);
  if (minLength < 0) minLength = offset;
  return { name, struct: camel(name), id: cls.MSG_ID, crc: cls.MAGIC_NUMBER, minLength, maxLength: offset, fields };
});
messages.sort((a, b) => a.id - b.id);

// The enum values the firmware uses, from the same registry (so none is typed by hand): the MAVLink enum
// name, node-mavlink's name for it, the C++ type, and the members (null: all of them), emitted as
// enums::<mav_name lower case>::k<Member> constants.
const ENUMS = [
  ['MAV_TYPE', 'MavType', 'uint8_t', ['QUADROTOR']],
  ['MAV_AUTOPILOT', 'MavAutopilot', 'uint8_t', ['PX4']],
  ['MAV_MODE_FLAG', 'MavModeFlag', 'uint8_t', null],
  ['MAV_STATE', 'MavState', 'uint8_t', null],
  ['MAV_RESULT', 'MavResult', 'uint8_t', null],
  ['MAV_SEVERITY', 'MavSeverity', 'uint8_t', null],
  ['MAV_PARAM_TYPE', 'MavParamType', 'uint8_t', ['INT32', 'REAL32']],
  ['MAV_FRAME', 'MavFrame', 'uint8_t', ['LOCAL_NED', 'GLOBAL', 'GLOBAL_RELATIVE_ALT', 'GLOBAL_INT',
    'GLOBAL_RELATIVE_ALT_INT']],
  ['MAV_LANDED_STATE', 'MavLandedState', 'uint8_t', null],
  ['MAV_VTOL_STATE', 'MavVtolState', 'uint8_t', ['UNDEFINED']],
  ['MAV_STANDARD_MODE', 'MavStandardMode', 'uint8_t', null],
  ['MAV_MODE_PROPERTY', 'MavModeProperty', 'uint32_t', null],
  ['MAV_PROTOCOL_CAPABILITY', 'MavProtocolCapability', 'uint64_t', ['MAVLINK2', 'PARAM_FLOAT',
    'PARAM_ENCODE_BYTEWISE', 'SET_POSITION_TARGET_LOCAL_NED', 'FTP', 'COMMAND_INT']],
  ['MAV_CMD', 'MavCmd', 'uint16_t', ['NAV_LAND', 'NAV_TAKEOFF', 'DO_SET_MODE', 'COMPONENT_ARM_DISARM',
    'REQUEST_MESSAGE', 'REQUEST_PROTOCOL_VERSION', 'REQUEST_AUTOPILOT_CAPABILITIES', 'PREFLIGHT_REBOOT_SHUTDOWN',
    'USER_1', 'GET_HOME_POSITION', 'SET_MESSAGE_INTERVAL', 'GET_MESSAGE_INTERVAL']],
  ['HIL_SENSOR_UPDATED_FLAGS', 'HilSensorUpdatedFlags', 'uint32_t', ['XACC', 'YACC', 'ZACC', 'XGYRO', 'YGYRO',
    'ZGYRO']],
  ['HIL_ACTUATOR_CONTROLS_FLAGS', 'HilActuatorControlsFlags', 'uint64_t', null],
  ['POSITION_TARGET_TYPEMASK', 'PositionTargetTypemask', 'uint16_t', null],
  ['MAV_SYS_STATUS_SENSOR', 'MavSysStatusSensor', 'uint32_t', ['SENSOR_3D_GYRO', 'SENSOR_3D_ACCEL',
    'SENSOR_ANGULAR_RATE_CONTROL', 'SENSOR_ATTITUDE_STABILIZATION', 'SENSOR_Z_ALTITUDE_CONTROL',
    'SENSOR_XY_POSITION_CONTROL', 'SENSOR_MOTOR_OUTPUTS', 'SENSOR_BATTERY']],
  ['MAV_BATTERY_FUNCTION', 'MavBatteryFunction', 'uint8_t', ['ALL']],
  ['MAV_BATTERY_TYPE', 'MavBatteryType', 'uint8_t', ['LIPO']],
  ['MAV_BATTERY_CHARGE_STATE', 'MavBatteryChargeState', 'uint8_t', null],
];
const CTYPE_MAX = { uint8_t: 0xff, uint16_t: 0xffff, uint32_t: 0xffffffff, uint64_t: Number.MAX_SAFE_INTEGER };
const enums = ENUMS.map(([mavName, jsName, ctype, wanted]) => {
  const table = [mavlink.minimal, mavlink.standard, mavlink.common].map((d) => d[jsName]).find((t) => t);
  if (!table) fail(`${mavName}: no ${jsName} in node-mavlink's registry`);
  const all = Object.entries(table).filter(([k, v]) => typeof v === 'number' && Number.isNaN(Number(k)));
  const members = (wanted || all.map(([k]) => k)).map((k) => {
    const v = table[k];
    if (typeof v !== 'number') fail(`${mavName}: no member ${k}`);
    if (v < 0 || v > CTYPE_MAX[ctype]) fail(`${mavName}_${k} = ${v} does not fit ${ctype}`);
    const cname = `k${k.toLowerCase().split('_').filter((x) => x).map((x) => x[0].toUpperCase() + x.slice(1)).join('')}`;
    return { name: k, cname, value: v };
  });
  return { mavName, jsName, ctype, members };
});

const out = [];
const w = (s = '') => out.push(s);
w(`// Generated at build time by tools/mavlink/generate_messages.js from node-mavlink`);
w(`// ${version('node-mavlink')} (mavlink-mappings ${version('mavlink-mappings')}). Do not edit.`);
w('#pragma once');
w('#include <stddef.h>');
w('#include <stdint.h>');
w('');
w('#include "modules/mavlink/wire.h"');
w('');
w('namespace nnfc::mavlink {');
w('');
w('// One message\'s framing facts: what the parser needs to check a frame it has not decoded.');
w('struct MessageInfo {');
w('  uint32_t id;');
w('  uint8_t crc_extra;');
w('  uint8_t min_length;  // the payload without MAVLink 2 extension fields');
w('  uint8_t max_length;  // with them');
w('  const char* name;');
w('};');
w('');
w('namespace msg {');
for (const m of messages) {
  w('');
  w(`// ${m.name} (id ${m.id}). pack() writes kMaxLength bytes; unpack() zero-extends a truncated payload.`);
  w(`struct ${m.struct} {`);
  w(`  static constexpr uint32_t kId = ${m.id};`);
  w(`  static constexpr uint8_t kCrcExtra = ${m.crc};`);
  w(`  static constexpr uint8_t kMinLength = ${m.minLength};`);
  w(`  static constexpr uint8_t kMaxLength = ${m.maxLength};`);
  w(`  static constexpr const char* kName = "${m.name}";`);
  for (const f of m.fields) {
    const ext = f.extension ? '  // extension' : '';
    w(`  ${f.ctype} ${f.cname}${f.count > 1 ? `[${f.count}]` : ''}{};${ext}`);
  }
  w('');
  w('  void pack(uint8_t* p) const {');
  for (const f of m.fields) {
    if (f.count > 1) w(`    for (int i = 0; i < ${f.count}; ++i) wire::put(p + ${f.offset} + i * ${f.size}, ${f.cname}[i]);`);
    else w(`    wire::put(p + ${f.offset}, ${f.cname});`);
  }
  w('  }');
  w(`  static ${m.struct} unpack(const uint8_t* payload, size_t length) {`);
  w('    uint8_t p[kMaxLength] = {};');
  w('    for (size_t i = 0; i < length && i < kMaxLength; ++i) p[i] = payload[i];');
  w(`    ${m.struct} m;`);
  for (const f of m.fields) {
    if (f.count > 1) w(`    for (int i = 0; i < ${f.count}; ++i) wire::get(p + ${f.offset} + i * ${f.size}, m.${f.cname}[i]);`);
    else w(`    wire::get(p + ${f.offset}, m.${f.cname});`);
  }
  w('    return m;');
  w('  }');
  w('  // Calls v(name, field) for each field in wire order (arrays as arrays): tests and generic code.');
  for (const cv of ['', ' const']) {
    w(`  template <class V>`);
    w(`  void visit(V&& v)${cv} {`);
    for (const f of m.fields) w(`    v("${f.name}", ${f.cname});`);
    w('  }');
  }
  w('};');
}
w('');
w('}  // namespace msg');
w('');
w('// MAVLink enum values (those the generator lists), one namespace per enum, named as MAVLink names it.');
w('namespace enums {');
for (const e of enums) {
  w(`namespace ${e.mavName.toLowerCase()} {`);
  for (const m of e.members) w(`inline constexpr ${e.ctype} ${m.cname} = ${m.value};  // ${e.jsName}.${m.name}`);
  w(`}  // namespace ${e.mavName.toLowerCase()}`);
}
w('}  // namespace enums');
w('');
w('// Sorted by id for find_message().');
w('inline constexpr MessageInfo kMessages[] = {');
for (const m of messages) w(`    {${m.id}, ${m.crc}, ${m.minLength}, ${m.maxLength}, "${m.name}"},`);
w('};');
w(`inline constexpr size_t kMessageCount = ${messages.length};`);
w('');
w('// Calls f.template operator()<M>() for every generated message type M.');
w('template <class F>');
w('void for_each_message_type(F&& f) {');
for (const m of messages) w(`  f.template operator()<msg::${m.struct}>();`);
w('}');
w('');
w('}  // namespace nnfc::mavlink');
w('');

const text = out.join('\n');
fs.mkdirSync(path.dirname(output), { recursive: true });
// Unchanged output keeps its timestamp, so nothing that includes it rebuilds.
if (!fs.existsSync(output) || fs.readFileSync(output, 'utf8') !== text) fs.writeFileSync(output, text);
