#!/usr/bin/env node
// Checks nnfc's SHA-256 (firmware/core/sha256.h, as written by tests/fw/sha256_vectors.cpp) against
// Node's crypto module on the same deterministic inputs, whole and fed in pieces.
//   sha256_check.js VECTORS_FILE
'use strict';
const crypto = require('crypto');
const fs = require('fs');

const file = process.argv[2];
if (!file) {
  console.error('usage: sha256_check.js VECTORS_FILE');
  process.exit(2);
}
const lines = fs.readFileSync(file, 'utf8').split('\n').filter(Boolean);
let bad = 0;
for (const line of lines) {
  const [len, whole, chunked] = line.split(' ');
  const n = Number(len);
  const input = Buffer.alloc(n);
  for (let i = 0; i < n; ++i) input[i] = (Math.imul(i, 131) + n * 7) & 0xff;  // sha256_vectors.cpp: the same
  const want = crypto.createHash('sha256').update(input).digest('hex');
  if (whole !== want || chunked !== want) {
    console.error(`length ${n}: nnfc ${whole} (chunked ${chunked}), Node's crypto ${want}`);
    ++bad;
  }
}
if (lines.length < 130 || bad) {
  console.error(`${bad} of ${lines.length} digests differ`);
  process.exit(1);
}
console.log(`all ${lines.length} digests equal Node's crypto (lengths 0..130 and up to 1000003 bytes)`);
