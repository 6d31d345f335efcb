// The caregiver's view of what Candor believes about the person: each
// preference in force with the sentence that says where it came from
// ("When you corrected me on Sunday, ..."), a Forget button that asks first,
// and the history of preferences no longer held.

/** Draws the preferences and asks before forgetting one. */
export class CaregiverView {
  constructor({ section, personName, list, history, historyBox, dialog, dialogText, onForget }) {
    this.section = section;
    this.personName = personName;
    this.list = list;
    this.history = history;
    this.historyBox = historyBox;
    this.dialog = dialog;
    this.dialogText = dialogText;
    this.onForget = onForget;
    this.pending = null;
    this.returnFocus = null;
    dialog.addEventListener("close", () => {
      const preference = this.pending;
      this.pending = null;
      if (dialog.returnValue === "forget" && preference) this.onForget(preference);
      if (this.returnFocus && this.returnFocus.isConnected) this.returnFocus.focus();
    });
  }

  /** Shows the person's preferences: `current` and `old` lists from the service. */
  show(person, current, old) {
    this.section.hidden = false;
    this.personName.textContent = person;
    this.list.replaceChildren();
    if (!current.length) {
      const li = document.createElement("li");
      li.className = "none";
      li.textContent = "No preferences are held.";
      this.list.append(li);
    }
    for (const p of current) this.list.append(this.item(p, true));
    this.history.replaceChildren();
    for (const p of old) this.history.append(this.item(p, false));
    this.historyBox.hidden = old.length === 0;
  }

  item(p, forgettable) {
    const li = document.createElement("li");
    li.className = "preference";
    li.dataset.term = p.term;
    const words = document.createElement("p");
    words.className = "provenance";
    words.textContent = p.sentence || p.term;
    const term = document.createElement("code");
    term.className = "term";
    term.textContent = p.term;
    const meta = document.createElement("p");
    meta.className = "meta";
    meta.textContent = [p.source, p.until ? `no longer held since ${p.until}` : null]
      .filter(Boolean)
      .join(" · ");
    li.append(words, term);
    if (meta.textContent) li.append(meta);
    if (forgettable) {
      const forget = document.createElement("button");
      forget.type = "button";
      forget.className = "danger forget";
      forget.textContent = "Forget";
      forget.setAttribute("aria-label", `Forget: ${p.sentence || p.term}`);
      forget.addEventListener("click", () => this.ask(p, forget));
      li.append(forget);
    }
    return li;
  }

  ask(p, button) {
    this.pending = p.term;
    this.returnFocus = button;
    this.dialogText.textContent = p.sentence || p.term;
    this.dialog.returnValue = "";
    this.dialog.showModal();
  }
}
