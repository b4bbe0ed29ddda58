// Opens a .ulg written by nnfc's ULog writer with @foxglove/ulog (an independent reader) and checks it
// against the JSON expectation that tests/ulog/ulog_oracle_log writes: header, info, parameters, topics
// (subscriptions, message counts, field names in order, sampled values), logged strings, dropouts.
// Usage: node ulog_check.js EXPECTATION.json    Exit status 0 only if everything matches.
'use strict';
const fs = require('fs');
const path = require('path');
const { ULog, MessageType } = require(path.join(__dirname, 'node_modules/@foxglove/ulog'));
const { FileReader } = require(path.join(__dirname, 'node_modules/@foxglove/ulog/node'));

const errors = [];
function fail(msg) {
  if (errors.length < 50) errors.push(msg);
}
function eq(got, want, what) {
  if (got !== want) fail(`${what}: got ${String(got)}, want ${String(want)}`);
}

// Expected values: numbers (float32 fields compare after rounding the double to float32), strings for
// 64-bit integers ("123"), "NaN"/"Infinity" for non-finite floats, booleans, strings for char arrays.
function sameValue(got, want) {
  if (typeof got === 'bigint') return typeof want === 'string' && got === BigInt(want);
  if (typeof got === 'boolean') return got === want;
  if (typeof got === 'string') return got === want;
  if (typeof got === 'number') {
    if (want === 'NaN') return Number.isNaN(got);
    if (want === 'Infinity') return got === Infinity;
    if (want === '-Infinity') return got === -Infinity;
    return typeof want === 'number' && (got === want || got === Math.fround(want));
  }
  return false;
}

async function main() {
  const expPath = process.argv[2];
  if (!expPath) throw new Error('usage: node ulog_check.js EXPECTATION.json');
  const exp = JSON.parse(fs.readFileSync(expPath, 'utf8'));
  const reader = new FileReader(exp.file);
  const u = new ULog(reader);
  await u.open();
  const h = u.header;

  eq(h.version, exp.version, 'header version');
  eq(h.timestamp, BigInt(exp.timestamp), 'header timestamp');
  if (!h.flagBits) fail('no flag bits message');
  for (const [k, v] of Object.entries(exp.info)) eq(h.information.get(k), v, `info ${k}`);
  for (const [k, pieces] of Object.entries(exp.info_multi)) {
    // foxglove groups multi-info by its full key "char[N] name": collect every key with that name.
    const got = [];
    for (const [key, val] of h.information) if (key.endsWith(' ' + k)) got.push(...val);
    eq(JSON.stringify(got.sort()), JSON.stringify([...pieces].sort()), `info_multi ${k}`);
  }
  eq(h.parameters.size, Object.keys(exp.parameters).length, 'parameter count');
  for (const [k, v] of Object.entries(exp.parameters)) {
    const p = h.parameters.get(k);
    if (!p) fail(`parameter ${k} missing`);
    else if (!sameValue(p.value, v)) fail(`parameter ${k}: got ${p.value}, want ${v}`);
  }

  // Subscriptions and counts.
  const counts = u.dataMessageCounts();
  eq(u.subscriptions.size, exp.topics.length, 'subscription count');
  for (const t of exp.topics) {
    const s = u.subscriptions.get(t.msg_id);
    if (!s) {
      fail(`msg id ${t.msg_id} (${t.name}) not subscribed`);
      continue;
    }
    eq(s.name, t.name, `msg id ${t.msg_id} name`);
    eq(s.multiId, t.multi_id, `${t.name} multi id`);
    eq(counts.get(t.msg_id) ?? 0, t.count, `${t.name}/${t.multi_id} message count`);
    const visible = s.fields.filter((f) => !f.name.startsWith('_')).map((f) => f.name);
    eq(JSON.stringify(visible), JSON.stringify(t.fields), `${t.name} fields`);
  }

  // Values, per topic in file order (readMessages yields by timestamp; each topic's own order is kept).
  const byId = new Map(exp.topics.map((t) => [t.msg_id, { t, seen: 0, next: 0 }]));
  const logs = [];
  const dropouts = [];
  let paramChanges = 0;
  let lastTs = -1n;
  for await (const m of u.readMessages()) {
    if (m.type === MessageType.Log) logs.push(m);
    else if (m.type === MessageType.Dropout) dropouts.push(m.duration);
    else if (m.type === MessageType.Parameter) paramChanges++;
    else if (m.type === MessageType.Data) {
      if (m.value.timestamp < lastTs) fail(`data out of time order at ${m.value.timestamp}`);
      lastTs = m.value.timestamp;
      const e = byId.get(m.msgId);
      if (!e) continue;
      const idx = e.seen++;
      const sample = e.t.samples[e.next];
      if (!sample || sample.index !== idx) continue;
      e.next++;
      for (const [field, want] of Object.entries(sample.values)) {
        const got = m.value[field];
        const ok = Array.isArray(want)
          ? Array.isArray(got) && got.length === want.length && got.every((g, i) => sameValue(g, want[i]))
          : sameValue(got, want);
        if (!ok) fail(`${e.t.name}/${e.t.multi_id} #${idx} ${field}: got ${JSON.stringify(got, (k, v) => (typeof v === 'bigint' ? v.toString() : v))}, want ${JSON.stringify(want)}`);
      }
      for (const k of Object.keys(m.value)) if (!(k in sample.values)) fail(`${e.t.name} #${idx}: unexpected field ${k}`);
    }
  }
  for (const { t, next } of byId.values()) eq(next, t.samples.length, `${t.name}/${t.multi_id} samples checked`);

  eq(logs.length, exp.logs.length, 'logged string count');
  exp.logs.forEach((want, i) => {
    const got = logs[i];
    if (!got) return;
    eq(got.logLevel, 48 + want.level, `log ${i} level (ASCII digit)`);
    eq(got.timestamp, BigInt(want.timestamp), `log ${i} timestamp`);
    eq(got.message, want.text, `log ${i} text`);
  });
  eq(JSON.stringify(dropouts), JSON.stringify(exp.dropouts), 'dropouts');
  eq(paramChanges, exp.parameter_changes, 'parameter changes in the data section');
  await reader.close?.();

  const total = exp.topics.reduce((a, t) => a + t.count, 0);
  if (errors.length) {
    console.error(`ulog_check: ${exp.file}: ${errors.length} mismatch(es):\n  ` + errors.join('\n  '));
    process.exit(1);
  }
  const sampled = exp.topics.reduce((a, t) => a + t.samples.length, 0);
  console.log(`ulog_check: ${exp.file}: OK (${exp.topics.length} subscriptions, ${total} data messages, ` +
    `${sampled} sampled messages compared field by field, ${logs.length} logged strings, ${dropouts.length} dropout)`);
}

main().catch((e) => {
  console.error(`ulog_check: ${e.stack || e}`);
  process.exit(1);
});
