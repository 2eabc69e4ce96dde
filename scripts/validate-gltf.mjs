#!/usr/bin/env node
// Validates glTF 2.0 files (.gltf, .glb) with the Khronos glTF-Validator and
// exits non-zero if any file has an error (warnings, infos and hints are
// printed but pass; with --strict a warning fails too).
//
// The validator is not a dependency of the repository; install it anywhere:
//   npm install --prefix /tmp/gv gltf-validator
// and tell the script where it is, either way:
//   GLTF_VALIDATOR=/tmp/gv/node_modules/gltf-validator node scripts/validate-gltf.mjs [--strict] a.glb b.gltf
//   NODE_PATH=/tmp/gv/node_modules node scripts/validate-gltf.mjs a.glb b.gltf
//
// Exit status: 0 no errors (nor warnings, with --strict), 1 some file has
// errors (or warnings, with --strict), 2 usage, unreadable
// file or validator not found.

import { createRequire } from "node:module";
import { readFile } from "node:fs/promises";
import path from "node:path";

function loadValidator() {
  const require = createRequire(import.meta.url);
  const where = process.env.GLTF_VALIDATOR;
  try {
    // CommonJS resolution honours NODE_PATH; GLTF_VALIDATOR names the package folder.
    return require(where ? path.resolve(where) : "gltf-validator");
  } catch (e) {
    console.error(
      `validate-gltf: cannot load gltf-validator (${where ?? "from NODE_PATH"}): ${e.message}\n` +
        "  install it with `npm install --prefix /tmp/gv gltf-validator` and set\n" +
        "  GLTF_VALIDATOR=/tmp/gv/node_modules/gltf-validator or NODE_PATH=/tmp/gv/node_modules",
    );
    process.exit(2);
  }
}

const strict = process.argv.includes("--strict");
const files = process.argv.slice(2).filter((a) => a !== "--strict");
if (files.length === 0) {
  console.error("usage: node scripts/validate-gltf.mjs [--strict] FILE.glb|FILE.gltf ...");
  process.exit(2);
}
const validator = loadValidator();

let failed = 0;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate-gltf: cannot read ${file}: ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    // Our files embed their buffers; anything external is an error.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  const i = report.issues;
  console.log(
    `${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints` +
      (report.info ? ` (${report.info.totalTriangleCount ?? "?"} triangles)` : ""),
  );
  for (const m of i.messages) {
    const severity = ["error", "warning", "info", "hint"][m.severity] ?? m.severity;
    console.log(`  ${severity} ${m.code}: ${m.message}${m.pointer ? ` at ${m.pointer}` : ""}`);
  }
  if (i.numErrors > 0 || (strict && i.numWarnings > 0)) failed += 1;
}
if (failed > 0) {
  const what = strict ? "errors or warnings" : "errors";
  console.error(`validate-gltf: ${failed} of ${files.length} files have ${what}`);
  process.exit(1);
}
