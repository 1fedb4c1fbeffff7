// Validates a glTF/GLB file with the Khronos glTF validator (npm `gltf-validator`) and prints its
// report as JSON. Usage: node tests/gltf_validate.js FILE VALIDATOR_PREFIX (the folder that
// `npm install --prefix VALIDATOR_PREFIX gltf-validator` filled; .ci/run uses /opt/gltf-validator).
const fs = require('fs');
const path = require('path');
const validator = require(path.join(process.argv[3], 'node_modules', 'gltf-validator'));
const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
validator
  .validateBytes(bytes, { maxIssues: 100 })
  .then((report) => console.log(JSON.stringify(report.issues)))
  .catch((e) => {
    console.error(String(e));
    process.exit(3);
  });
