// Reading the printed terms the service sends ("(removePill Levodopa 3 1)",
// "(planFor state8 ((preference beforeActivity 1)) (...))") into nested
// arrays, so the page can find a hint's compartment and a plan's steps
// without string matching. Symbols and numbers stay strings; a string
// literal keeps its quotes so it prints back as it came.

/** Reads one printed term; returns null when the text is not a term. */
export function readTerm(text) {
  if (typeof text !== "string") return null;
  const tokens = text.match(/"(?:[^"\\]|\\.)*"|\|[^|]*\||[()]|[^\s()]+/g);
  if (!tokens) return null;
  let at = 0;
  function next() {
    const token = tokens[at++];
    if (token === undefined || token === ")") return undefined;
    if (token !== "(") return token;
    const list = [];
    while (at < tokens.length && tokens[at] !== ")") {
      const item = next();
      if (item === undefined) return undefined;
      list.push(item);
    }
    if (tokens[at] !== ")") return undefined;
    at++;
    return list;
  }
  const term = next();
  return term === undefined || at !== tokens.length ? null : term;
}

/** Prints a term read by readTerm back as text. */
export function printTerm(term) {
  return Array.isArray(term) ? `(${term.map(printTerm).join(" ")})` : String(term);
}

/**
 * The compartment a plan action names: `(removePill MED DAY SLOT)` or
 * `(addPill MED DAY SLOT)` with day and slot as indexes or names.
 * Returns {verb, med, day, slot} with day and slot as names, or null.
 */
export function actionPlace(term, days, slots) {
  const t = typeof term === "string" ? readTerm(term) : term;
  if (!Array.isArray(t) || t.length < 4) return null;
  const name = (value, names) => {
    const n = Number(value);
    if (Number.isInteger(n) && n >= 0 && n < names.length) return names[n];
    return names.includes(value) ? value : null;
  };
  const day = name(t[2], days);
  const slot = name(t[3], slots);
  if (day === null || slot === null) return null;
  return { verb: String(t[0]), med: String(t[1]), day, slot };
}

/**
 * A printed plan `(planFor CASE (PREFERENCES...) (ACTIONS...))` as
 * {head, case, preferences, actions}, each part printed; null if it is not one.
 */
export function readPlan(text) {
  const t = readTerm(text);
  if (!Array.isArray(t) || t.length !== 4 || !Array.isArray(t[2]) || !Array.isArray(t[3])) {
    return null;
  }
  return {
    head: String(t[0]),
    case: String(t[1]),
    preferences: t[2].map(printTerm),
    actions: t[3].map(printTerm),
  };
}
