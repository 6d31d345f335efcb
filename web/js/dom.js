// One helper for the page's many small elements.

/** A new `tag` element with a class and text (either may be left out). */
export function el(tag, className, text) {
  const node = document.createElement(tag);
  if (className) node.className = className;
  if (text !== undefined) node.textContent = text;
  return node;
}
