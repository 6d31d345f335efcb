// How symbols are shown to a person: the service's spoken names when it
// sends them, else the symbol split at its capitals ("VitaminD" -> "Vitamin D");
// each medication's colour; each source label's style.

let spokenNames = {};

/** Sets the spoken names the service sent ({symbol: words}). */
export function setSpoken(names) {
  spokenNames = names && typeof names === "object" ? names : {};
}

/** The words for a symbol. */
export function spoken(symbol) {
  const s = String(symbol);
  if (spokenNames[s]) return spokenNames[s];
  return s.replace(/([a-z])([A-Z])/g, "$1 $2").replace(/^./, (c) => c.toUpperCase());
}

/**
 * A short label for a token where room is tight: a one-word name's first
 * four letters ("Levo"), else the first word's three and the others'
 * initials ("Vit D").
 */
export function abbreviation(symbol) {
  const [first, ...rest] = spoken(symbol).split(/\s+/);
  if (!rest.length) return first.length > 5 ? first.slice(0, 4) : first;
  return [first.slice(0, 3), rest.map((w) => w[0] || "").join("")].join(" ");
}

// Fills that all carry white text at a contrast of at least 4.5:1 (WCAG AA),
// far enough apart in hue to tell side by side. The label, not the colour,
// says what a pill is.
const PILL_COLOURS = ["#1f5fa8", "#9a3412", "#166534", "#6b21a8", "#9d174d", "#115e59", "#854d0e", "#3f3f46"];

/** The fill of a medication's tokens: stable for a name, distinct for the first few. */
export function pillColour(med, meds) {
  const known = meds.indexOf(med);
  if (known >= 0) return PILL_COLOURS[known % PILL_COLOURS.length];
  let hash = 0;
  for (const ch of String(med)) hash = (hash * 31 + ch.charCodeAt(0)) >>> 0;
  return PILL_COLOURS[hash % PILL_COLOURS.length];
}

/** The CSS class of a fact's source label: "Rule fired" -> "src-rule-fired". */
export function sourceClass(label) {
  return "src-" + String(label).toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "");
}

/** Whether a source label says the robot worked the fact out rather than was told it. */
export function isInferred(label) {
  return /rule fired|inferred|analogy/i.test(String(label));
}
