// node --test web/test/  (bind: a message source feeding the page's state; here the `load` message)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { bind, loadLine, makeState, resetState } from '../src/bind.js';
import { Emitter } from '../src/emitter.js';

const twin = { renderer: { domElement: null }, sceneGraph: () => null };

test('a load message is the state the HUD and the XR panel show, until the next one', () => {
  const source = new Emitter();
  const state = makeState(twin);
  let changes = 0;
  bind(source, state, twin, { changed: () => (changes += 1) });
  assert.equal(state.load, null);
  const message = 'the service is overloaded: frames arrive 0.30 s late (controller.hold_after_s = 0.1 s): the robot holds until fresh frames arrive';
  source._emit('load', { type: 'load', t: 12.5, overloaded: true, frames: 90, shed: 3, late: 4, age_s: 0.3, message });
  assert.equal(state.load.overloaded, true);
  assert.equal(changes, 1);
  assert.equal(loadLine(state.load), 'the server is overloaded: frames late, the robot holds (3 of 90 frames shed)');
  source._emit('load', { type: 'load', t: 14.0, overloaded: false, frames: 90, shed: 0, age_s: 0.004, message: 'recovered' });
  assert.equal(state.load.overloaded, false);
  resetState(state);
  assert.equal(state.load, null);
});

test('shedding alone is said without the hold', () => {
  assert.equal(loadLine({ message: 'the service is overloaded: 40 of the last 90 frames shed', shed: 40, late: 0, frames: 90 }), 'the server is overloaded (40 of 90 frames shed)');
});
