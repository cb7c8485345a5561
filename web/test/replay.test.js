// node --test web/test/  (the replay player on a synthetic timeline: a fake fetch and a manual clock)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Replay, upperBound } from '../src/replay.js';

// 0.0 welcome, 0.0 scene, then per 0.1 s a frame, an intent and a robot state; controller at 0.25 and 0.75
function timeline() {
  const messages = [
    { t: 0, type: 'welcome', msg: { type: 'welcome', session_id: 's' } },
    { t: 0.001, type: 'scene', msg: { type: 'scene', objects: [], slots: [] } },
  ];
  for (let k = 1; k <= 10; k++) {
    const t = k / 10;
    for (const type of ['frame', 'intent', 'robot']) messages.push({ t, type, msg: { type, t: 100 + t, k } });
    if (k === 3 || k === 8) messages.push({ t: t - 0.05, type: 'controller', msg: { type: 'controller', state: k === 3 ? 'commit' : 'grasp', phase: 'object', target_id: 'a' } });
  }
  messages.sort((a, b) => a.t - b.t);
  return { complete: true, duration_s: 1.0, messages };
}

function player() {
  let clock = 0;
  const ticks = [];
  const rewinds = [];
  const seen = [];
  const replay = new Replay('recording.json', {
    fetch: async () => ({ ok: true, json: async () => timeline() }),
    now: () => clock,
    schedule: (fn) => ticks.push(fn),
    rewind: () => rewinds.push(replay.time),
  });
  for (const type of ['welcome', 'scene', 'frame', 'intent', 'robot', 'controller']) replay.on(type, (m) => seen.push([type, m.k ?? null]));
  const step = (ms) => {
    clock += ms;
    const fns = ticks.splice(0);
    fns.forEach((fn) => fn());
  };
  return { replay, seen, rewinds, step };
}

test('upperBound: the first message later than t', () => {
  const m = [{ t: 0 }, { t: 1 }, { t: 1 }, { t: 2 }];
  assert.equal(upperBound(m, -1), 0);
  assert.equal(upperBound(m, 0), 1);
  assert.equal(upperBound(m, 1), 3);
  assert.equal(upperBound(m, 5), 4);
});

test('load shows the opening (welcome, scene) paused at 0', async () => {
  const { replay, seen } = player();
  await replay.load();
  assert.deepEqual(seen, [['welcome', null], ['scene', null]]);
  assert.equal(replay.state, 'paused');
  assert.equal(replay.duration, 1);
  assert.deepEqual(replay.markers().map((m) => m.kind), ['commit', 'grasp']);
});

test('play emits every message in order on the clock, at the chosen speed, and ends', async () => {
  const { replay, seen, step } = player();
  await replay.load();
  seen.length = 0;
  replay.play();
  step(150); // 0.15 s
  assert.deepEqual(seen, [['frame', 1], ['intent', 1], ['robot', 1]]);
  replay.setSpeed(4);
  step(100); // +0.4 s -> 0.55
  assert.ok(Math.abs(replay.time - 0.55) < 1e-9, replay.time);
  assert.equal(seen.filter(([type]) => type === 'intent').length, 5);
  assert.equal(seen.filter(([type]) => type === 'controller').length, 1);
  replay.pause();
  step(1000);
  assert.ok(Math.abs(replay.time - 0.55) < 1e-9, 'paused: the clock stands still');
  replay.play();
  for (let i = 0; i < 5; i++) step(100);
  assert.equal(replay.state, 'ended');
  assert.equal(replay.playing, false);
  assert.equal(seen.filter(([type]) => type === 'frame').length, 10);
});

test('a seek forward emits the low-rate messages and only the latest high-rate ones', async () => {
  const { replay, seen, rewinds } = player();
  await replay.load();
  seen.length = 0;
  replay.seek(0.9);
  assert.deepEqual(seen, [['controller', null], ['controller', null], ['frame', 9], ['intent', 9], ['robot', 9]]);
  assert.deepEqual(rewinds, []);
});

test('a seek backwards rewinds and replays from the start, opening included', async () => {
  const { replay, seen, rewinds } = player();
  await replay.load();
  replay.seek(1);
  seen.length = 0;
  replay.seek(0.4);
  assert.equal(rewinds.length, 1);
  assert.deepEqual(seen, [['welcome', null], ['scene', null], ['controller', null], ['frame', 4], ['intent', 4], ['robot', 4]]);
  seen.length = 0;
  replay.seek(-3); // clamped to 0
  assert.equal(replay.time, 0);
  assert.deepEqual(seen, [['welcome', null], ['scene', null]]);
});

test('a failed load is an error message and the failed state', async () => {
  const errors = [];
  const replay = new Replay('nope.json', { fetch: async () => ({ ok: false, status: 404, text: async () => 'not found\n' }), schedule: () => {} });
  replay.on('error', (m) => errors.push(m));
  assert.equal(await replay.load(), null);
  assert.equal(replay.state, 'failed');
  assert.match(errors[0].message, /nope\.json: HTTP 404 not found/);
});
