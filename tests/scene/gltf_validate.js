// Validates a .glb with the Khronos glTF validator (npm gltf-validator) and prints the counts
// of its report; exits 1 on any error, 2 when the validator cannot run.
// Usage: node gltf_validate.js FILE.glb
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  // A global npm install is not on node's default search path.
  const root = require('child_process').execSync('npm root -g').toString().trim();
  validator = require(path.join(root, 'gltf-validator'));
}

const file = process.argv[2];
if (!file) {
  console.error('usage: node gltf_validate.js FILE.glb');
  process.exit(2);
}
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {maxIssues: 1000})
    .then((report) => {
      const issues = report.issues;
      for (const m of issues.messages) {
        if (m.severity <= 1) console.log(`${m.severity === 0 ? 'error' : 'warning'}: ${m.code} ${m.pointer || ''} ${m.message}`);
      }
      console.log(`errors ${issues.numErrors} warnings ${issues.numWarnings} infos ${issues.numInfos} hints ${issues.numHints}`);
      process.exit(issues.numErrors > 0 ? 1 : 0);
    })
    .catch((error) => {
      console.error('validator failed: ' + error);
      process.exit(2);
    });
