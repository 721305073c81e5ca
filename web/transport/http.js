// @ts-check
/**
 * @file fetch() with the access token, a timeout, latency measurement and the API's JSON
 * errors turned into ApiError. The token normally travels in the HttpOnly cookie that the
 * server set when the page was opened with ?token=; when the page knows it, it is also sent
 * as X-Tandem-Token so that a blocked cookie does not lock the operator out.
 */

/** An API call that failed: HTTP status (0 when the server was unreachable) and the error body. */
export class ApiError extends Error {
  /**
   * @param {number} status
   * @param {string} code
   * @param {string} message
   * @param {string | null} field
   */
  constructor(status, code, message, field) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.code = code;
    this.field = field;
  }
}

/**
 * @typedef {object} HttpOptions
 * @property {string | null} token  Sent as X-Tandem-Token when not null.
 * @property {number} timeoutMs
 * @property {(latencyMs: number) => void} [onLatency]  Called after each answered request.
 */

export class HttpClient {
  /** @param {HttpOptions} options */
  constructor(options) {
    this.options = options;
  }

  /** @param {string} [contentType] @returns {Record<string, string>} */
  headers(contentType) {
    /** @type {Record<string, string>} */
    const h = { Accept: 'application/json' };
    if (this.options.token) h['X-Tandem-Token'] = this.options.token;
    if (contentType) h['Content-Type'] = contentType;
    return h;
  }

  /**
   * One request; resolves to the Response when its status is 2xx, else throws ApiError.
   * @param {string} method @param {string} path @param {RequestInit} init
   * @param {number} [timeoutMs]  Instead of the client's.
   * @returns {Promise<Response>}
   */
  async send(method, path, init, timeoutMs = this.options.timeoutMs) {
    const controller = new AbortController();
    const timer = setTimeout(() => controller.abort(), timeoutMs);
    const outer = init.signal;
    if (outer) outer.addEventListener('abort', () => controller.abort(), { once: true });
    const start = performance.now();
    /** @type {Response} */
    let res;
    try {
      res = await fetch(path, { ...init, method, signal: controller.signal, credentials: 'same-origin' });
    } catch (e) {
      const aborted = outer?.aborted === true;
      throw new ApiError(0, aborted ? 'aborted' : 'network', aborted ? 'request cancelled' : 'server unreachable', null);
    } finally {
      clearTimeout(timer);
    }
    this.options.onLatency?.(performance.now() - start);
    if (!res.ok) throw await toApiError(res);
    return res;
  }

  /**
   * A JSON request; `body` is serialised when given.
   * @param {string} method @param {string} path @param {unknown} [body]
   * @returns {Promise<any>}
   */
  async json(method, path, body) {
    const init = body === undefined
      ? { headers: this.headers() }
      : { headers: this.headers('application/json'), body: JSON.stringify(body) };
    const res = await this.send(method, path, init);
    return res.json();
  }

  /**
   * POSTs a binary body (audio, ...) and reads the JSON answer.
   * @param {string} path @param {Blob | ArrayBuffer} body @param {string} contentType
   * @param {number} [timeoutMs]  Instead of the client's (the server decodes speech meanwhile).
   * @returns {Promise<any>}
   */
  async upload(path, body, contentType, timeoutMs) {
    const res = await this.send('POST', path, { headers: this.headers(contentType), body }, timeoutMs);
    return res.json();
  }

  /**
   * An image or other binary resource.
   * @param {string} path @param {AbortSignal} [signal] @returns {Promise<Blob>}
   */
  async blob(path, signal) {
    const res = await this.send('GET', path, { headers: this.headers(), signal });
    return res.blob();
  }
}

/** @param {Response} res @returns {Promise<ApiError>} */
async function toApiError(res) {
  try {
    /** @type {import('../protocol/wire.js').ApiErrorBody} */
    const body = await res.json();
    const e = body.error;
    return new ApiError(res.status, e.code, e.message, e.field ?? null);
  } catch {
    return new ApiError(res.status, 'http_' + res.status, res.statusText || 'request failed', null);
  }
}

/**
 * Runs at most one request at a time and, while one is in flight, keeps only the newest
 * pending input: for controls that fire faster than the server answers (orbit drags, head
 * sliders), so the last thing the operator asked for is always what gets sent.
 * @template T
 */
export class LatestWins {
  /** @param {(input: T) => Promise<void>} run */
  constructor(run) {
    this.run = run;
    this.busy = false;
    /** @type {{ input: T } | null} */
    this.pending = null;
  }

  /** @param {T} input */
  push(input) {
    this.pending = { input };
    if (!this.busy) void this.drain();
  }

  async drain() {
    this.busy = true;
    while (this.pending) {
      const { input } = this.pending;
      this.pending = null;
      try {
        await this.run(input);
      } catch {
        // run() reports its own errors; keep draining so a newer input still goes out.
      }
    }
    this.busy = false;
  }
}
