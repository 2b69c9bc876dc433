// Validates a .glb with the Khronos glTF validator and prints its issue counts and messages as
// JSON. Usage: node validate_gltf.mjs FILE.glb
import validator from "gltf-validator";
import { readFileSync } from "node:fs";

const bytes = new Uint8Array(readFileSync(process.argv[2]));
const r = await validator.validateBytes(bytes, { maxIssues: 100 });
console.log(JSON.stringify({
  errors: r.issues.numErrors,
  warnings: r.issues.numWarnings,
  infos: r.issues.numInfos,
  messages: r.issues.messages.map((m) => `${m.severity} ${m.code} ${m.pointer ?? ""} ${m.message}`),
}));
