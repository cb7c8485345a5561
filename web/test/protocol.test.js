// node --test web/test/  (pure functions; no browser, no three.js)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { AheadClient, PROTOCOL, fragmentParams } from '../src/protocol.js';

test('the fragment names the operator, the token and the socket', () => {
  const p = fragmentParams('#token=abc&operator=alice&ws=ws://127.0.0.1:8765/');
  assert.equal(p.operator, 'alice');
  assert.equal(p.token, 'abc');
  assert.equal(p.ws, 'ws://127.0.0.1:8765/');
  assert.equal(fragmentParams('').operator, null);
});

test('a controller names its operator in hello; an observer never does', () => {
  const controller = new AheadClient({ url: 'ws://x/', role: 'controller', operator: 'alice' }).hello();
  assert.equal(controller.operator, 'alice');
  assert.equal(controller.protocol, PROTOCOL);
  assert.equal(controller.handedness, 'right');
  const unnamed = new AheadClient({ url: 'ws://x/', role: 'controller' }).hello();
  assert.ok(!('operator' in unnamed));
  const observer = new AheadClient({ url: 'ws://x/', role: 'observer', operator: 'alice' }).hello();
  assert.ok(!('operator' in observer) && !('handedness' in observer));
});
