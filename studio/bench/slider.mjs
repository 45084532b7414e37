// What one slider step costs in the studio: the core (WebAssembly, in Node's V8) clamps the pose
// and gives the part matrices. Also: a walk generated, and a clip played frame by frame.
import { readFileSync, existsSync } from 'node:fs';
import { initSync, Session } from '../pkg/actorkit_wasm.js';

initSync({ module: readFileSync(new URL('../pkg/actorkit_wasm_bg.wasm', import.meta.url)) });

const median = (xs) => xs.sort((a, b) => a - b)[xs.length >> 1];
function time(label, n, f) {
  const runs = [];
  for (let r = 0; r < 7; r++) {
    const t = performance.now();
    for (let i = 0; i < n; i++) f(i);
    runs.push(((performance.now() - t) * 1000) / n);
  }
  console.log(`${label}: median ${median(runs).toFixed(1)} µs (7 runs of ${n})`);
}

const actors = [['mannequin', new Session()]];
const robot = new URL('../../../shared/assets/gltf/RobotExpressive.glb', import.meta.url);
if (existsSync(robot)) actors.push(['RobotExpressive', Session.open('RobotExpressive.glb', readFileSync(robot), [], new Uint32Array(), new Uint8Array())]);
else console.log('RobotExpressive: skipped (asset missing)');

for (const [name, s] of actors) {
  const pose = JSON.parse(s.rest_pose());
  const knee = Object.keys(pose.joints).find((j) => j.startsWith('knee')) ?? Object.keys(pose.joints)[1];
  time(`${name} slider step (clamp + matrices, ${s.joint_count} joints, ${s.part_count} parts)`, 2000, (i) => {
    pose.joints[knee][0] = i % 150;
    const c = JSON.parse(s.clamp_pose(JSON.stringify(pose)));
    s.pose_matrices(JSON.stringify(c.pose));
  });
  if (s.humanoid) {
    let clip = 0;
    time(`${name} generate walk (6 s)`, 3, () => (clip = JSON.parse(s.generate('{"spec":"walk"}')).index));
    s.play_matrices(clip, 0);
    time(`${name} play one frame of the walk`, 2000, (i) => s.play_matrices(clip, i % 180));
  }
}

// Live control: after a minute at the keys, what one display frame costs (the controller run
// from its recorded commands, the body stepped on from the last frame, its part matrices).
{
  const { Stage } = await import('../pkg/actorkit_wasm.js');
  const stage = new Stage();
  stage.set_scene(readFileSync(new URL('../../examples/reconstruction.json', import.meta.url), 'utf8'));
  const cmds = [];
  for (let s = 0; s < 60 * 120; s += 240) cmds.push({ step: s, command: ['walk', 'turn-left', 'straight', 'run', 'walk'][(s / 240) % 5] });
  const input = JSON.stringify(cmds);
  for (let f = 1; f <= 60 * 30; f++) stage.live(0, input, f / 30);
  let t = 60;
  time('live control: one display frame after 60 s at the keys (mannequin)', 200, () => {
    t += 1 / 60;
    stage.live(0, input, t);
  });
}
