import assert from 'node:assert/strict';
import { test } from 'node:test';
import { CONTACT_COLOURS, contactAt, contactColour } from '#contacts';

test('white for no finger, yellow for one, green for several', () => {
  assert.equal(contactColour(0), CONTACT_COLOURS.none);
  assert.equal(contactColour(1), CONTACT_COLOURS.one);
  assert.equal(contactColour(2), CONTACT_COLOURS.several);
  assert.equal(contactColour(5), CONTACT_COLOURS.several);
  assert.equal(new Set(Object.values(CONTACT_COLOURS)).size, 3);
});

test('an object without a record at a sample has no contact', () => {
  const touched = { contacts: [{ fingers: ['index'], points: [[0, 0, 0]] }] };
  assert.deepEqual(contactAt(touched, 0).fingers, ['index']);
  assert.deepEqual(contactAt({ contacts: [] }, 3), { fingers: [], other_bodies: [], points: [], forces: [] });
});
