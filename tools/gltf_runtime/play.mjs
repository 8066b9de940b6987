// Play a .glb in three.js (an independent glTF runtime) and run the Khronos glTF Validator on it.
// node play.mjs FILE.glb ANIMATION NODE[,NODE...] FPS FRAME0 FRAME1 PER_FRAME   (NODE: a glTF node index)
// prints JSON: {"errors": n, "warnings": n, "codes": [...], "quats": {NODE: [[x, y, z, w], ...]}}
import fs from "node:fs";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import validator from "gltf-validator";

const [file, animName, nodeList, fps, f0, f1, per] = process.argv.slice(2);
const bytes = new Uint8Array(fs.readFileSync(file));
const report = await validator.validateBytes(bytes, { maxIssues: 100 });
const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(buf, "", ok, fail));
const clip = gltf.animations.find((a) => a.name === animName) || gltf.animations[0];
const mixer = new THREE.AnimationMixer(gltf.scene);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);     // a repeating action wraps its last instant back to the start
action.clampWhenFinished = true;
action.play();
const names = nodeList.split(",");
const byNode = new Map();
for (const [obj, assoc] of gltf.parser.associations) {
  if (assoc && assoc.nodes !== undefined && !byNode.has(String(assoc.nodes))) byNode.set(String(assoc.nodes), obj);
}
const out = Object.fromEntries(names.map((n) => [n, []]));
const n = Math.round((Number(f1) - Number(f0)) * Number(per));
const q = new THREE.Quaternion();
for (let i = 0; i <= n; i++) {
  const t = (Number(f0) + i / Number(per)) / Number(fps);
  mixer.setTime(t);
  gltf.scene.updateMatrixWorld(true);
  for (const name of names) {
    const obj = byNode.get(name);
    obj.getWorldQuaternion(q);
    out[name].push([q.x, q.y, q.z, q.w]);
  }
}
const codes = report.issues.messages.filter((m) => m.severity === 0).map((m) => m.code);
console.log(JSON.stringify({ errors: report.issues.numErrors, warnings: report.issues.numWarnings, codes, quats: out }));
