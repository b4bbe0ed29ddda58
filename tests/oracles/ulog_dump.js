// Prints what @foxglove/ulog (an independent ULog reader) sees in a .ulg file, as JSON: the source of
// the expected values in tests/ulog/ulog_reader_test.cpp. Usage: node ulog_dump.js FILE [topic ...]
'use strict';
const { ULog, MessageType } = require('@foxglove/ulog');
const { FileReader } = require('@foxglove/ulog/node');

function plain(v) {
  if (typeof v === 'bigint') return v.toString();
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

(async () => {
  const [file, ...topics] = process.argv.slice(2);
  const reader = new FileReader(file);
  const u = new ULog(reader);
  await u.open();
  const h = u.header;
  const counts = u.dataMessageCounts();
  const out = {
    version: h.version, timestamp: h.timestamp.toString(),
    formats: h.definitions.size,
    nested_formats: [...h.definitions.values()].filter((d) => d.fields.some((f) => f.isComplex)).map((d) => d.name),
    parameters: h.parameters.size,
    info: Object.fromEntries([...h.information.entries()].filter(([k]) => !k.includes(' ')).map(([k, v]) => [k, plain(v)])),
    subscriptions: [...u.subscriptions.entries()].map(([id, s]) => ({ id, name: s.name, multi_id: s.multiId, count: counts.get(id) ?? 0 })),
    data_messages: [...counts.values()].reduce((a, b) => a + b, 0),
    log_messages: u.logCount(),
    time_range: u.timeRange().map(String),
    by_type: {}, logs: [], dropouts: [], first: {}, last: {},
  };
  for await (const m of u.readMessages()) {
    out.by_type[String.fromCharCode(m.type)] = (out.by_type[String.fromCharCode(m.type)] ?? 0) + 1;
    if (m.type === MessageType.Log) out.logs.push({ level: m.logLevel, timestamp: m.timestamp.toString(), text: m.message });
    if (m.type === MessageType.Dropout) out.dropouts.push(m.duration);
    if (m.type === MessageType.Data) {
      const s = u.subscriptions.get(m.msgId);
      const key = `${s.name}/${s.multiId}`;
      if (topics.includes(s.name)) {
        if (!(key in out.first)) out.first[key] = plain(m.value);
        out.last[key] = plain(m.value);
      }
    }
  }
  await reader.close?.();
  console.log(JSON.stringify(out, null, 1));
})().catch((e) => { console.error(e); process.exit(1); });
