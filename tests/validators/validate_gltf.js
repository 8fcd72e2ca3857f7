// Validates a .glb with the Khronos glTF validator and prints one JSON line: the issue counts,
// the first messages, and the names of the nodes that carry a mesh.
const fs = require('fs');
const validator = require('gltf-validator');
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes).then((report) => {
  const len = new DataView(bytes.buffer).getUint32(12, true);
  const doc = JSON.parse(Buffer.from(bytes.slice(20, 20 + len)).toString('utf8'));
  const names = (doc.nodes || []).filter((n) => n.mesh !== undefined).map((n) => n.name);
  console.log(JSON.stringify({
    errors: report.issues.numErrors,
    warnings: report.issues.numWarnings,
    messages: report.issues.messages.slice(0, 5),
    unused: report.issues.messages.filter((m) => m.code === 'UNUSED_OBJECT').map((m) => m.pointer),
    mesh_nodes: names,
  }));
}).catch((e) => { console.error(String(e)); process.exit(1); });
