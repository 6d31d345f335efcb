// The organizer grid: days across, times of day down, as the case's
// vocabulary has them; each pill a coloured, labelled token; the compartment
// the current hint is about outlined; compartments that break a
// prescription marked with a sign as well as a colour. Tapping a token takes
// that pill out; tapping a compartment's "+" puts the chosen medication in.
// Arrow keys move between compartments.

import { spoken, abbreviation, pillColour } from "./names.js";
import { el } from "./dom.js";

/** Draws the organizer into the page and calls back on taps. */
export class OrganizerView {
  constructor({ table, tools, choices, violationList, onPlace, onRemove }) {
    this.table = table;
    this.tools = tools;
    this.choices = choices;
    this.violationList = violationList;
    this.onPlace = onPlace;
    this.onRemove = onRemove;
    this.model = null;
    this.hint = null;
    this.editable = false;
    this.chosen = null;
    table.addEventListener("keydown", (e) => this.moveFocus(e));
  }

  /** The organizer as the service reports it. */
  show(model) {
    this.model = model;
    if (!this.chosen || !model.medications.includes(this.chosen)) {
      this.chosen = model.medications[0] || null;
    }
    this.draw();
  }

  /** The compartment a hint is about ({day, slot, verb, med}), or null. */
  setHint(hint) {
    this.hint = hint;
    this.draw();
  }

  /** Whether taps send events (a live session is open). */
  setEditable(editable) {
    this.editable = editable;
    this.draw();
  }

  draw() {
    const m = this.model;
    if (!m) return;
    this.drawTools(m);
    const focused = document.activeElement && this.table.contains(document.activeElement)
      ? document.activeElement.dataset.focusKey
      : null;
    this.table.replaceChildren();
    const caption = document.createElement("caption");
    caption.className = "visually-hidden";
    caption.textContent = "The week's compartments: days across, times of day down.";
    this.table.append(caption);

    const head = document.createElement("tr");
    head.append(document.createElement("td"));
    for (const day of m.days) {
      const th = document.createElement("th");
      th.scope = "col";
      th.innerHTML = `<span class="long"></span><span class="short" aria-hidden="true"></span>`;
      th.querySelector(".long").textContent = spoken(day);
      th.querySelector(".short").textContent = spoken(day).slice(0, 3);
      head.append(th);
    }
    const thead = document.createElement("thead");
    thead.append(head);
    this.table.append(thead);

    const body = document.createElement("tbody");
    m.slots.forEach((slot, row) => {
      const tr = document.createElement("tr");
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = spoken(slot);
      tr.append(th);
      m.days.forEach((day, col) => tr.append(this.cell(m, day, slot, row, col)));
      body.append(tr);
    });
    this.table.append(body);

    this.drawViolations(m);
    if (focused) {
      const again = this.table.querySelector(`[data-focus-key="${CSS.escape(focused)}"]`);
      if (again) again.focus();
    }
  }

  cell(m, day, slot, row, col) {
    const td = document.createElement("td");
    td.className = "cell";
    td.dataset.day = day;
    td.dataset.slot = slot;
    const pills = m.pills.filter((p) => p.day === day && p.slot === slot && p.count > 0);
    const broken = m.violations.filter(
      (v) => v.day === day && (v.slot === slot || !m.slots.includes(v.slot)),
    );
    const hinted = this.hint && this.hint.day === day && this.hint.slot === slot;
    if (hinted) td.classList.add("hinted");
    if (broken.length) td.classList.add("broken");

    const words = pills.length
      ? pills.map((p) => `${p.count} ${spoken(p.med)}`).join(", ")
      : "empty";
    let label = `${spoken(day)} ${spoken(slot)}: ${words}`;
    if (hinted) label += ". The robot's hint is about this compartment";
    if (broken.length) label += `. Breaks a prescription: ${broken.map(describeViolation).join("; ")}`;
    td.setAttribute("aria-label", label);

    if (broken.length) {
      const sign = document.createElement("span");
      sign.className = "broken-sign";
      sign.setAttribute("aria-hidden", "true");
      sign.title = broken.map(describeViolation).join("; ");
      sign.textContent = "!";
      td.append(sign);
    }
    const stack = document.createElement("div");
    stack.className = "pills";
    for (const p of pills) {
      const token = document.createElement(this.editable ? "button" : "span");
      token.className = "pill";
      token.style.setProperty("--pill", pillColour(p.med, m.medications));
      token.innerHTML = `<span class="long"></span><span class="short" aria-hidden="true"></span>`;
      token.querySelector(".long").textContent = spoken(p.med);
      token.querySelector(".short").textContent = abbreviation(p.med);
      token.title = spoken(p.med);
      if (p.count > 1) {
        const n = document.createElement("span");
        n.className = "count";
        n.textContent = `×${p.count}`;
        token.append(n);
      }
      const what = `${p.count > 1 ? `one of ${p.count}` : "the"} ${spoken(p.med)} from ${spoken(day)} ${spoken(slot)}`;
      if (this.editable) {
        token.type = "button";
        token.setAttribute("aria-label", `Take out ${what}`);
        token.dataset.focusKey = `pill:${day}:${slot}:${p.med}`;
        token.dataset.row = row;
        token.dataset.col = col;
        token.addEventListener("click", () => this.onRemove(p.med, day, slot));
      } else {
        token.setAttribute("aria-label", `${p.count} ${spoken(p.med)}`);
      }
      stack.append(token);
    }
    td.append(stack);
    if (this.editable && this.chosen) {
      const add = document.createElement("button");
      add.type = "button";
      add.className = "add";
      add.textContent = "+";
      add.setAttribute("aria-label", `Put a ${spoken(this.chosen)} in ${spoken(day)} ${spoken(slot)}`);
      add.dataset.focusKey = `add:${day}:${slot}`;
      add.dataset.row = row;
      add.dataset.col = col;
      add.addEventListener("click", () => this.onPlace(this.chosen, day, slot));
      td.append(add);
    }
    return td;
  }

  // The medications and their colours: choices to put in when taps send
  // events, a legend otherwise.
  drawTools(m) {
    this.tools.hidden = m.medications.length === 0;
    this.tools.querySelector("legend").textContent = this.editable
      ? "Tap a compartment's + to put in"
      : "The week's pills";
    this.tools.querySelector(".tip").hidden = !this.editable;
    this.choices.replaceChildren();
    for (const med of m.medications) {
      const label = el("label", "med-choice");
      if (this.editable) {
        const radio = document.createElement("input");
        radio.type = "radio";
        radio.name = "medication";
        radio.value = med;
        radio.checked = med === this.chosen;
        radio.addEventListener("change", () => {
          this.chosen = med;
          this.draw();
        });
        label.append(radio);
      }
      const swatch = el("span", "pill", spoken(med));
      swatch.style.setProperty("--pill", pillColour(med, m.medications));
      label.append(swatch);
      this.choices.append(label);
    }
  }

  drawViolations(m) {
    this.violationList.replaceChildren();
    for (const v of m.violations) {
      const li = document.createElement("li");
      li.textContent = describeViolation(v);
      this.violationList.append(li);
    }
    this.violationList.hidden = m.violations.length === 0;
  }

  // Arrow keys move to the same kind of control in the neighbouring compartment.
  moveFocus(e) {
    const moves = { ArrowLeft: [0, -1], ArrowRight: [0, 1], ArrowUp: [-1, 0], ArrowDown: [1, 0] };
    const move = moves[e.key];
    const from = e.target;
    if (!move || !from.dataset || from.dataset.row === undefined) return;
    const row = Number(from.dataset.row) + move[0];
    const col = Number(from.dataset.col) + move[1];
    const target =
      this.table.querySelector(`[data-row="${row}"][data-col="${col}"].add`) ||
      this.table.querySelector(`[data-row="${row}"][data-col="${col}"]`);
    if (target) {
      e.preventDefault();
      target.focus();
    }
  }
}

/** A broken prescription in words: "Levodopa on Wednesday at noon: not before an activity". */
export function describeViolation(v) {
  const where = v.slot && v.slot !== "allDay" ? `${spoken(v.day)} ${spoken(v.slot)}` : spoken(v.day);
  return `${spoken(v.med)}, ${where}: ${spoken(v.kind).toLowerCase()}`;
}
