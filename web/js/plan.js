// The plan: the plan under the person's preferences and the alternative
// plan under the other value of the deciding preference, printed as the
// paper prints them, each step also in words; and the decomposition tree,
// collapsible, with the facts behind each method's choice.

import { readPlan, actionPlace } from "./terms.js";
import { spoken } from "./names.js";
import { el } from "./dom.js";

/** Draws the plan section. */
export class PlanView {
  constructor({ section, body }) {
    this.section = section;
    this.body = body;
  }

  /**
   * Shows `plan` ({plan, alternatives, tree}: printed plan, printed
   * alternative plans, and the plan's JSON with its decomposition), in the
   * organizer's vocabulary.
   */
  show(plan, days, slots, problem) {
    this.body.replaceChildren();
    if (!plan || !plan.plan) {
      this.section.hidden = !problem;
      if (problem) this.body.append(el("p", "plan-problem", `No plan: ${problem}`));
      return;
    }
    this.section.hidden = false;
    this.body.append(this.printed("The plan", plan.plan, "current-plan", days, slots));
    for (const alternative of plan.alternatives || []) {
      this.body.append(this.printed("The plan if you preferred otherwise", alternative, "alternative-plan", days, slots));
    }
    if (plan.tree && Array.isArray(plan.tree.tree)) {
      const details = document.createElement("details");
      details.className = "tree";
      const summary = document.createElement("summary");
      summary.textContent = "How the planner worked it out";
      details.append(summary, decomposition(plan.tree));
      this.body.append(details);
    }
  }

  printed(title, text, className, days, slots) {
    const box = document.createElement("div");
    box.className = `printed-plan ${className}`;
    const h = document.createElement("h3");
    h.textContent = title;
    const code = document.createElement("pre");
    code.textContent = text;
    box.append(h, code);
    const parsed = readPlan(text);
    if (parsed) {
      const steps = document.createElement("ol");
      steps.className = "steps";
      for (const action of parsed.actions) {
        const li = document.createElement("li");
        li.textContent = stepWords(action, days, slots);
        steps.append(li);
      }
      if (!parsed.actions.length) {
        const li = document.createElement("li");
        li.textContent = "Nothing left to do.";
        steps.append(li);
      }
      box.append(steps);
    }
    return box;
  }
}

/** A plan step in words: "Take a Levodopa out of Wednesday noon". */
export function stepWords(action, days, slots) {
  const place = actionPlace(action, days, slots);
  if (!place) return action;
  const where = `${spoken(place.day)} ${spoken(place.slot)}`;
  if (/^!?removePill$/.test(place.verb)) return `Take a ${spoken(place.med)} out of ${where}`;
  if (/^!?addPill$/.test(place.verb)) return `Put a ${spoken(place.med)} in ${where}`;
  return action;
}

// The plan's decomposition ({roots, tree: [{id, task, method?, branch?,
// children?, support?}]}) as nested lists: compound tasks open
// and close, each with the facts its method's precondition used.
function decomposition(planJson) {
  const nodes = new Map(planJson.tree.map((n) => [n.id, n]));
  const seen = new Set();
  const list = (ids) => {
    const ul = document.createElement("ul");
    for (const id of ids) {
      const node = nodes.get(id);
      if (!node || seen.has(id)) continue;
      seen.add(id);
      ul.append(item(node));
    }
    return ul;
  };
  const because = (support) => {
    const ul = document.createElement("ul");
    ul.className = "because";
    for (const s of support || []) {
      const li = document.createElement("li");
      const code = document.createElement("code");
      code.textContent = s.fact;
      const label = document.createElement("span");
      label.className = "source";
      label.textContent = s.source;
      li.append("because ", code, " ", label);
      ul.append(li);
    }
    return ul;
  };
  const item = (node) => {
    const li = document.createElement("li");
    if (Array.isArray(node.children)) {
      const details = document.createElement("details");
      details.open = true;
      const summary = document.createElement("summary");
      const code = document.createElement("code");
      code.textContent = node.task;
      summary.append(code, ` by ${node.branch}`);
      details.append(summary, because(node.support), list(node.children));
      li.append(details);
    } else {
      const code = document.createElement("code");
      code.textContent = node.task;
      li.append(code);
    }
    return li;
  };
  return list(planJson.roots || []);
}
