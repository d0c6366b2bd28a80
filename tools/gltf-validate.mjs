#!/usr/bin/env node
// tools/gltf-validate.mjs FILE.gltf|FILE.glb ...
// Runs the Khronos glTF Validator (npm package gltf-validator, installed by tools/setup into
// build/node/) on each file, with external buffers and images resolved next to the file.
// Prints one summary line per file and every error and warning; exits 1 when any file has an
// error (warnings, infos and hints do not fail), 2 on bad usage or a missing validator.
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const prefix = process.env.FROND_NODE_PREFIX || path.join(here, '..', 'build', 'node');
let validator;
try {
  validator = createRequire(path.join(prefix, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`gltf-validate: gltf-validator not found under ${prefix} (run tools/setup)`);
  process.exit(2);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: gltf-validate.mjs FILE.gltf|FILE.glb ...');
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];

async function validate(file) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 200,
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
              `${i.numHints} hints (glTF Validator ${report.validatorVersion})`);
  for (const m of i.messages) {
    if (m.severity > 1) continue;  // infos and hints: counted above, not listed
    console.log(`  ${severities[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
  }
  return i.numErrors;
}

let failed = 0;
for (const file of files) {
  try {
    if (await validate(file) > 0) failed++;
  } catch (e) {
    console.log(`${file}: cannot validate: ${e}`);
    failed++;
  }
}
process.exit(failed > 0 ? 1 : 0);
