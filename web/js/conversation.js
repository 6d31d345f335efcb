// The conversation: the robot's hints with their level, its explanations
// (each opens into its triples and every fact it stands on, with the fact's
// source label styled by kind, so what the person told the robot and what
// the robot worked out look different at a glance), its questions, and the
// person's words.

import { sourceClass, isInferred } from "./names.js";
import { el } from "./dom.js";

/** The conversation log and the box to say something in. */
export class ConversationView {
  constructor({ list, form, input, onSay }) {
    this.list = list;
    this.onSay = onSay;
    form.addEventListener("submit", (e) => {
      e.preventDefault();
      const text = input.value.trim();
      if (!text) return;
      input.value = "";
      this.onSay(text);
    });
  }

  /** Clears the log (a new session). */
  clear() {
    this.list.replaceChildren();
  }

  /** The person said `text`. */
  person(text) {
    const li = this.entry("person", "You");
    li.querySelector(".words").textContent = text;
  }

  /** One action of the robot, as the protocol carries it. */
  robot(action) {
    switch (action.action) {
      case "say":
        return this.say(action);
      case "explain":
        return this.explain(action);
      case "confirm":
        return this.confirm(action);
      case "ask": {
        const li = this.entry("robot ask", "Robot asks");
        li.querySelector(".words").textContent = action.text;
        return li;
      }
      case "error": {
        const li = this.entry("robot error", "Problem");
        li.querySelector(".words").textContent = action.message;
        return li;
      }
      default:
        return null;
    }
  }

  say(action) {
    const li = this.entry(action.level ? "robot hint" : "robot", action.level ? "Robot's hint" : "Robot");
    if (action.level) {
      li.querySelector(".who").append(" ", el("span", `level level-${action.level}`, action.level));
    }
    li.querySelector(".words").textContent = action.text;
    return li;
  }

  explain(action) {
    const li = this.entry("robot explanation", "Robot explains");
    li.querySelector(".words").textContent = action.text;
    const details = el("details", "chain");
    details.append(el("summary", null, "How the robot knows this"));

    if (action.triples && action.triples.length) {
      details.append(...titledList("The reasons", "triples", action.triples, (item, triple) => {
        item.append(el("code", null, triple));
      }));
    }
    if (action.trace && action.trace.length) {
      details.append(...titledList("Every fact, and where it came from", "trace", action.trace, (item, [fact, label]) => {
        item.className = isInferred(label) ? "inferred" : "told";
        item.append(el("span", `source ${sourceClass(label)}`, label), " ", el("code", null, fact));
      }));
    }
    li.append(details);
    return li;
  }

  confirm(action) {
    const li = this.entry("robot confirm", "Robot asks");
    li.querySelector(".words").textContent = action.text;
    const buttons = el("div", "answers");
    for (const answer of ["Yes", "No"]) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = answer;
      b.addEventListener("click", () => {
        buttons.querySelectorAll("button").forEach((x) => (x.disabled = true));
        this.onSay(answer.toLowerCase());
      });
      buttons.append(b);
    }
    li.append(buttons);
    return li;
  }

  entry(kind, who) {
    const li = document.createElement("li");
    li.className = `turn ${kind}`;
    li.innerHTML = `<span class="who"></span> <span class="words"></span>`;
    li.querySelector(".who").textContent = who;
    this.list.append(li);
    // The log scrolls itself; the page stays where the person left it.
    this.list.scrollTop = this.list.scrollHeight;
    return li;
  }
}

// A heading and a list of `items`, each list item filled by `fill(li, item)`.
function titledList(title, className, items, fill) {
  const ul = el("ul", className);
  for (const item of items) {
    const li = document.createElement("li");
    fill(li, item);
    ul.append(li);
  }
  return [el("h3", null, title), ul];
}
