// SPDX-License-Identifier: GPL-3.0-or-later
// Validates glTF files with the Khronos glTF-Validator (npm package gltf-validator).
// usage: node gltf_validate.mjs FILE... ; exits 0 when every file has zero errors, 1 when
// any has errors, 2 on bad usage, 77 when the validator package is not installed (ctest
// treats 77 as "skipped"). The package is looked up in $GLTF_VALIDATOR_MODULES, else in
// <repo>/build-tools/node/node_modules (scripts/install-gltf-validator.sh installs it there).
import fs from 'node:fs';
import path from 'node:path';
import {createRequire} from 'node:module';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const modules = process.env.GLTF_VALIDATOR_MODULES ||
    path.resolve(here, '..', '..', 'build-tools', 'node', 'node_modules');
let validator;
try {
  validator = createRequire(path.join(modules, 'noop.js'))('gltf-validator');
} catch (e) {
  console.error(`gltf_validate: gltf-validator not found under ${modules}; skipping`);
  process.exit(77);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node gltf_validate.mjs FILE...');
  process.exit(2);
}
let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(file));
  } catch (e) {
    console.error(`${file}: cannot read: ${e.message}`);
    failed = true;
    continue;
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 1000,
    externalResourceFunction: (uri) =>
        fs.promises.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
              `${i.numHints} hints`);
  for (const m of i.messages) {
    if (m.severity <= 1) {
      console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
  }
  if (i.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
