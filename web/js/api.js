// Talking to candor-serve: REST under /v1 with the bearer token, and the
// session's WebSocket carrying the event protocol of ARCHITECTURE.md.
// Every failure becomes an ApiError with the HTTP status and the service's
// {"error": {"code", "message"}}, so the page can tell "sign in again"
// (401) from "not yours to see" (403).

/** A refused or failed request: status 0 when the service could not be reached. */
export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

/** The REST API for one token. */
export class Api {
  constructor(token) {
    this.token = token;
  }

  async request(method, path, body) {
    const headers = { Authorization: `Bearer ${this.token}`, Accept: "application/json" };
    if (body !== undefined) headers["Content-Type"] = "application/json";
    let response;
    try {
      response = await fetch(path, {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
        cache: "no-store",
      });
    } catch (e) {
      throw new ApiError(0, "unreachable", `The service cannot be reached (${e.message}).`);
    }
    const text = await response.text();
    let json = null;
    try {
      json = text ? JSON.parse(text) : null;
    } catch {
      json = null;
    }
    if (!response.ok) {
      const error = json && json.error ? json.error : {};
      throw new ApiError(
        response.status,
        error.code || `http-${response.status}`,
        error.message || `${method} ${path} answered ${response.status}.`,
      );
    }
    return json;
  }

  /** What this token is: {role, people}. */
  whoami() {
    return this.request("GET", "/v1/whoami");
  }

  /**
   * The person's organizer in the case as the page draws it: days, times of
   * day, spoken names, medications, compartments, broken prescriptions, the
   * plan; for a caregiver also where each preference came from.
   */
  organizer(person, caseName) {
    return this.request(
      "GET",
      `/v1/people/${encodeURIComponent(person)}/page?case=${encodeURIComponent(caseName)}`,
    );
  }

  /** The person's preferences with provenance, and with `history` the superseded ones. */
  preferences(person, history) {
    return this.request(
      "GET",
      `/v1/people/${encodeURIComponent(person)}/preferences${history ? "?history=true" : ""}`,
    );
  }

  /** Forgets one preference (its printed term), as `candor prefs forget` does. */
  forget(person, preference) {
    return this.request("POST", `/v1/people/${encodeURIComponent(person)}/preferences/forget`, {
      preference,
    });
  }
}

/**
 * Opens the person's session socket. A browser cannot set headers on a
 * WebSocket handshake, so the token travels as a subprotocol
 * ("candor.bearer.TOKEN" beside "candor"), which the service checks as it
 * would an Authorization header.
 */
export function openSession(person, caseName, token, sessionId) {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  const query = new URLSearchParams({ person, case: caseName });
  if (sessionId) query.set("session", sessionId);
  return new WebSocket(`${scheme}//${location.host}/v1/sessions?${query}`, [
    "candor",
    `candor.bearer.${token}`,
  ]);
}
