// Contact colours of objects: white with no finger in contact, yellow with
// one, green with several (paper 000's virtual hand); the palm is not a
// finger (listed, not counted).

/** The colour (0xRRGGBB) of each contact status. */
export const CONTACT_COLOURS = Object.freeze({
  none: 0xffffff,
  one: 0xffd000,
  several: 0x1fbf3f,
});

/** The colour of an object touched by `fingerCount` fingers. */
export function contactColour(fingerCount) {
  if (fingerCount <= 0) {
    return CONTACT_COLOURS.none;
  }
  return fingerCount === 1 ? CONTACT_COLOURS.one : CONTACT_COLOURS.several;
}

/** An object's contact at motion sample `sample` (none when not recorded). */
export function contactAt(object, sample) {
  return object.contacts[sample] ?? { fingers: [], other_bodies: [], points: [], forces: [] };
}
