/**
 * Okabe–Ito colours: distinguishable with the common colour-vision deficiencies. Meaning is never
 * carried by colour alone: verdicts also get a word or a marker shape.
 */
export const PALETTE = {
  black: 0x000000,
  orange: 0xe69f00,
  skyBlue: 0x56b4e9,
  green: 0x009e73,
  yellow: 0xf0e442,
  blue: 0x0072b2,
  vermillion: 0xd55e00,
  purple: 0xcc79a7,
  grey: 0x999999,
  lightGrey: 0xdddddd,
  background: 0xffffff,
} as const;

/** Roles, so figures agree on what a colour means. */
export const ROLE = {
  curve: PALETTE.blue,
  approximation: PALETTE.vermillion,
  control: PALETTE.grey,
  pass: PALETTE.green,
  fail: PALETTE.vermillion,
  highlight: PALETTE.orange,
  isoS: PALETTE.blue,
  isoT: PALETTE.orange,
  surface: 0x9cc3e4,
  wire: 0x1f3b57,
} as const;

/**
 * What each palette colour is called in legends and lesson prose, so a legend names the colour
 * that is drawn. Vermillion reads as orange-red and purple as pink on screen, so those are their names.
 */
export const COLOUR_NAME: Readonly<Record<number, string>> = {
  [PALETTE.black]: 'black',
  [PALETTE.orange]: 'orange',
  [PALETTE.skyBlue]: 'light blue',
  [PALETTE.green]: 'green',
  [PALETTE.yellow]: 'yellow',
  [PALETTE.blue]: 'blue',
  [PALETTE.vermillion]: 'orange-red',
  [PALETTE.purple]: 'pink',
  [PALETTE.grey]: 'grey',
  [PALETTE.lightGrey]: 'light grey',
};

export function colourName(hex: number): string {
  const name = COLOUR_NAME[hex];
  if (name === undefined) throw new Error(`colour #${hex.toString(16).padStart(6, '0')} has no name in the palette`);
  return name;
}

export function cssColor(hex: number): string {
  return `#${hex.toString(16).padStart(6, '0')}`;
}
