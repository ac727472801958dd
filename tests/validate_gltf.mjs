// Runs the Khronos glTF validator (npm package gltf-validator) on one .glb or .gltf file.
// Usage: node validate_gltf.mjs VALIDATOR_DIR FILE
// Prints one JSON line {errors, warnings, infos, hints, messages}; exits 0 when the file has no
// errors, 1 when it has some, 2 when it could not be validated at all.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';

const [validatorDir, file] = process.argv.slice(2);
if (!validatorDir || !file) {
  console.error('usage: node validate_gltf.mjs VALIDATOR_DIR FILE');
  process.exit(2);
}
try {
  const require = createRequire(import.meta.url);
  const validator = require(path.resolve(validatorDir));
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 50,
    // A GLB carries everything; any external reference is itself a defect here.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    messages: issues.messages.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
  }));
  process.exit(issues.numErrors === 0 ? 0 : 1);
} catch (e) {
  console.error(`validate_gltf: ${e.message ?? e}`);
  process.exit(2);
}
