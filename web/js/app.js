// The organizer page: takes the person and the week from the address
// (?person=ID&case=NAME) and the token from the sign-in box or the address's
// fragment (#token=..., which the browser never sends to the server). With
// no accepted token it shows the sign-in box and no data. A robot's token
// opens the person's live session: taps on the organizer become `placed` and
// `removed` events, a pause with no taps becomes a `hesitated` event (as a
// robot's perception would report it), and the robot's actions fill the
// conversation, the hint's compartment and the plan. A caregiver's token
// shows the organizer, the plan and what Candor believes about the person,
// with Forget.

import { Api, ApiError, openSession } from "./api.js";
import { OrganizerView } from "./organizer.js";
import { ConversationView } from "./conversation.js";
import { PlanView } from "./plan.js";
import { CaregiverView } from "./caregiver.js";
import { actionPlace } from "./terms.js";
import { setSpoken, spoken } from "./names.js";

const $ = (id) => document.getElementById(id);
const TOKEN_KEY = "candor.token";
// How long a pause, in seconds, the page reports as a hesitation: the
// paper's example pause, unless the address says otherwise (?idle=N).
const DEFAULT_IDLE_SECONDS = 8;

const page = {
  person: null,
  caseName: null,
  api: null,
  role: null,
  socket: null,
  organizer: null,
  plan: null,
  startedAt: performance.now(),
  idleTimer: null,
  idleSeconds: DEFAULT_IDLE_SECONDS,
  refreshTimer: null,
};

const organizerView = new OrganizerView({
  table: $("grid"),
  tools: $("tools"),
  choices: $("med-choices"),
  violationList: $("violations"),
  onPlace: (med, day, slot) => sendEvent({ event: "placed", med, day, slot }),
  onRemove: (med, day, slot) => sendEvent({ event: "removed", med, day, slot }),
});
const conversation = new ConversationView({
  list: $("dialogue"),
  form: $("say-form"),
  input: $("say-input"),
  onSay: (text) => {
    conversation.person(text);
    sendEvent({ event: "said", text });
  },
});
const planView = new PlanView({ section: $("plan"), body: $("plan-body") });
const caregiverView = new CaregiverView({
  section: $("caregiver"),
  personName: $("caregiver-person"),
  list: $("preferences"),
  history: $("history"),
  historyBox: $("history-box"),
  dialog: $("forget-dialog"),
  dialogText: $("forget-what"),
  onForget: (term) => forget(term),
});

start();

function start() {
  const query = new URLSearchParams(location.search);
  page.person = query.get("person");
  page.caseName = query.get("case");
  const idle = Number(query.get("idle"));
  if (Number.isFinite(idle) && idle > 0) page.idleSeconds = idle;

  const token = takeFragmentToken() || sessionStorage.getItem(TOKEN_KEY);
  // A new #token=... on the same address does not reload the page.
  window.addEventListener("hashchange", () => {
    const given = takeFragmentToken();
    if (given && page.person && page.caseName) signIn(given);
  });

  $("sign-in-form").addEventListener("submit", (e) => {
    e.preventDefault();
    const form = new FormData(e.target);
    page.person = String(form.get("person")).trim();
    page.caseName = String(form.get("case")).trim();
    const given = String(form.get("token")).trim();
    sessionStorage.setItem(TOKEN_KEY, given);
    const url = new URL(location.href);
    url.search = new URLSearchParams({ person: page.person, case: page.caseName }).toString();
    url.hash = "";
    history.replaceState(null, "", url);
    signIn(given);
  });
  $("sign-out").addEventListener("click", signOut);
  // Leaving the page leaves the session, so the robot knows no one is at it.
  window.addEventListener("pagehide", closeSession);

  if (token && page.person && page.caseName) signIn(token);
  else showSignIn(null);
}

// The fragment's token is taken and wiped from the address bar, so it is
// neither bookmarked nor shown over the person's shoulder.
function takeFragmentToken() {
  const token = new URLSearchParams(location.hash.slice(1)).get("token");
  if (!token) return null;
  sessionStorage.setItem(TOKEN_KEY, token);
  history.replaceState(null, "", location.pathname + location.search);
  return token;
}

function showSignIn(message) {
  closeSession();
  $("workspace").hidden = true;
  $("sign-in").hidden = false;
  $("sign-out").hidden = true;
  $("who").textContent = "";
  $("person-input").value = page.person || "";
  $("case-input").value = page.caseName || "";
  $("token-input").value = "";
  showProblem(message);
  (page.person && page.caseName ? $("token-input") : $("person-input")).focus();
}

function signOut() {
  sessionStorage.removeItem(TOKEN_KEY);
  page.api = null;
  page.role = null;
  showSignIn(null);
}

function showProblem(message) {
  $("problem").hidden = !message;
  $("problem").textContent = message || "";
}

/** Checks the token, then shows what its role may see of the person. */
async function signIn(token) {
  showProblem(null);
  const api = new Api(token);
  let me;
  try {
    me = await api.whoami();
  } catch (e) {
    if (e instanceof ApiError && e.status === 401) {
      sessionStorage.removeItem(TOKEN_KEY);
      return showSignIn("That token was not accepted. Please sign in again.");
    }
    return showSignIn(e.message);
  }
  page.api = api;
  page.role = me.role;
  $("sign-in").hidden = true;
  $("sign-out").hidden = false;
  $("who").textContent = `${spoken(me.role)} · ${page.person} · ${page.caseName}`;

  try {
    await refreshOrganizer();
    if (me.role === "caregiver" || me.role === "admin") await refreshPreferences();
  } catch (e) {
    return accessProblem(e);
  }
  $("workspace").hidden = false;
  if (me.role === "robot") openLiveSession();
}

// A refusal shows why and hides every bit of data already drawn.
function accessProblem(e) {
  closeSession();
  $("workspace").hidden = true;
  $("caregiver").hidden = true;
  $("conversation").hidden = true;
  $("grid").replaceChildren();
  $("plan-body").replaceChildren();
  $("preferences").replaceChildren();
  $("history").replaceChildren();
  if (e instanceof ApiError && e.status === 403) {
    showProblem(`Access refused: this sign-in may not see ${page.person}'s data. (${e.message})`);
  } else if (e instanceof ApiError && e.status === 401) {
    sessionStorage.removeItem(TOKEN_KEY);
    showSignIn("That token was not accepted. Please sign in again.");
  } else {
    showProblem(e.message);
  }
}

async function refreshOrganizer() {
  const o = normalizeOrganizer(await page.api.organizer(page.person, page.caseName));
  page.organizer = o;
  setSpoken(o.spoken);
  organizerView.show(o);
  $("organizer-state").textContent = o.live
    ? "Live: as the robot sees it now."
    : "As the week's case gives it, planned with what Candor believes now.";
  showPlan(o.plan, o.planProblem);
}

function showPlan(plan, problem) {
  page.plan = plan;
  const o = page.organizer;
  planView.show(plan, o ? o.days : [], o ? o.slots : [], problem);
}

async function refreshPreferences() {
  const all = await page.api.preferences(page.person, true);
  const sentences = (page.organizer && page.organizer.preferenceSentences) || {};
  const { current, old } = normalizePreferences(all, sentences);
  caregiverView.show(page.person, current, old);
}

async function forget(term) {
  try {
    await page.api.forget(page.person, term);
    await refreshOrganizer();
    await refreshPreferences();
  } catch (e) {
    accessProblem(e);
  }
}

// --- the live session -------------------------------------------------------

function openLiveSession() {
  closeSession();
  conversation.clear();
  $("conversation").hidden = false;
  const socket = openSession(page.person, page.caseName, page.api.token);
  page.socket = socket;
  socket.addEventListener("open", () => {
    page.startedAt = performance.now();
    organizerView.setEditable(true);
    restartIdle();
  });
  socket.addEventListener("message", (e) => {
    let action;
    try {
      action = JSON.parse(e.data);
    } catch {
      return;
    }
    onAction(action);
  });
  socket.addEventListener("close", (e) => {
    if (page.socket !== socket) return;
    page.socket = null;
    organizerView.setEditable(false);
    stopIdle();
    if (e.code !== 1000) showProblem(`The session closed${e.reason ? `: ${e.reason}` : "."}`);
  });
}

function closeSession() {
  stopIdle();
  if (page.socket) {
    const s = page.socket;
    page.socket = null;
    s.close(1000, "page closed the session");
  }
}

function sendEvent(event) {
  if (!page.socket || page.socket.readyState !== WebSocket.OPEN) {
    showProblem("No session is open: the robot cannot hear you.");
    return;
  }
  const t = Math.round((performance.now() - page.startedAt) / 100) / 10;
  page.socket.send(JSON.stringify({ t, ...event }));
  if (event.event !== "hesitated") restartIdle();
  if (event.event === "placed" || event.event === "removed") scheduleRefresh();
}

function onAction(action) {
  conversation.robot(action);
  if (action.action === "say" && action.level) {
    organizerView.setHint(hintPlace(action));
  }
  if (action.plan && page.organizer) {
    // The hint carries the plan it came from; the organizer's report adds the
    // alternative and the decomposition when it is fetched next.
    showPlan({ ...(page.plan || {}), plan: action.plan });
  }
  scheduleRefresh();
}

// The compartment a hint is about: where the robot points, else its focus step.
function hintPlace(action) {
  if (action.point) return { day: action.point.day, slot: action.point.slot };
  const o = page.organizer;
  return o && action.focus ? actionPlace(action.focus, o.days, o.slots) : null;
}

// The organizer is fetched again shortly after the robot or the person acted.
function scheduleRefresh() {
  clearTimeout(page.refreshTimer);
  page.refreshTimer = setTimeout(() => {
    refreshOrganizer().catch(accessProblem);
  }, 150);
}

// One hesitation per pause: a pause of idleSeconds with no tap and no words.
function restartIdle() {
  stopIdle();
  page.idleTimer = setTimeout(() => {
    page.idleTimer = null;
    sendEvent({ event: "hesitated", seconds: page.idleSeconds });
  }, page.idleSeconds * 1000);
}

function stopIdle() {
  clearTimeout(page.idleTimer);
  page.idleTimer = null;
}

// --- what the service reports, in the page's terms ---------------------------

function normalizeOrganizer(o) {
  const pills = (o.compartments || []).map((p) => ({
    med: p.med,
    day: p.day,
    slot: p.slot,
    count: typeof p.count === "number" ? p.count : 1,
  }));
  const medications = o.medications && o.medications.length
    ? o.medications
    : [...new Set(pills.map((p) => p.med))];
  return {
    days: o.days || [],
    slots: o.slots || [],
    medications,
    pills,
    violations: o.violations || [],
    spoken: o.spoken || {},
    plan: o.plan && o.plan.plan ? o.plan : null,
    planProblem: o.plan && o.plan.error ? o.plan.error : null,
    live: Boolean(o.live),
    preferenceSentences: o.preferenceSentences || {},
  };
}

// The service's preference rows, each with the sentence of where it came
// from (for those in force) and when it stopped holding (for the others).
function normalizePreferences(all, sentences) {
  const list = (all && all.preferences) || [];
  const when = (seconds) => new Date(seconds * 1000).toLocaleString();
  const shown = list.map((p) => ({
    term: p.term,
    sentence: sentences[p.term] || null,
    source: [p.provenance, p.detail].filter(Boolean).join(": "),
    until: p.superseded_at ? when(p.superseded_at) : null,
  }));
  return { current: shown.filter((p) => !p.until), old: shown.filter((p) => p.until) };
}
