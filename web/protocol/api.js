// @ts-check
/**
 * @file The typed API client: one method per route of protocol/wire.js. Transport concerns
 * (token, timeouts, JSON errors, latency) live in transport/http.js.
 */
import { API_PREFIX } from './wire.js';

/** @typedef {import('./wire.js').WorkstationState} WorkstationState */
/** @typedef {import('./wire.js').SnapshotInfo} SnapshotInfo */
/** @typedef {import('./wire.js').SnapshotList} SnapshotList */
/** @typedef {import('./wire.js').HeadState} HeadState */
/** @typedef {import('./wire.js').ViewParams} ViewParams */
/** @typedef {import('./wire.js').VersionInfo} VersionInfo */
/** @typedef {import('./wire.js').SelectionAnswer} SelectionAnswer */
/** @typedef {import('./wire.js').SelectionRequest} SelectionRequest */
/** @typedef {import('./wire.js').SegmentationMode} SegmentationMode */
/** @typedef {import('./wire.js').Stroke} Stroke */
/** @typedef {import('./wire.js').Job} Job */
/** @typedef {import('./wire.js').JobList} JobList */
/** @typedef {import('./wire.js').JobRequest} JobRequest */
/** @typedef {import('./wire.js').EStopState} EStopState */
/** @typedef {import('./wire.js').FacetSet} FacetSet */
/** @typedef {import('./wire.js').FacetsRequest} FacetsRequest */
/** @typedef {import('./wire.js').FacetImage} FacetImage */
/** @typedef {import('./wire.js').ClearingDoc} ClearingDoc */
/** @typedef {import('./wire.js').ClearingRequest} ClearingRequest */
/** @typedef {import('./wire.js').ActivityList} ActivityList */
/** @typedef {import('./wire.js').LogEntry} LogEntry */
/** @typedef {import('./wire.js').PerceivedWorld} PerceivedWorld */
/** @typedef {import('./wire.js').TableDoc} TableDoc */
/** @typedef {import('./wire.js').VoiceAnswer} VoiceAnswer */
/** @typedef {import('../transport/http.js').HttpClient} HttpClient */

export class TandemApi {
  /** @param {HttpClient} http */
  constructor(http) {
    this.http = http;
  }

  /** @returns {Promise<VersionInfo>} */
  version() {
    return this.http.json('GET', `${API_PREFIX}/version`);
  }

  /** @returns {Promise<WorkstationState>} */
  state() {
    return this.http.json('GET', `${API_PREFIX}/state`);
  }

  /** What the robot perceived: supports, fitted objects, occupancy. @returns {Promise<PerceivedWorld>} */
  world() {
    return this.http.json('GET', `${API_PREFIX}/world`);
  }

  /** Removes a wrong fit from the world model. @param {number} id @returns {Promise<PerceivedWorld>} */
  forgetObject(id) {
    return this.http.json('DELETE', `${API_PREFIX}/world/objects/${encodeURIComponent(String(id))}`);
  }

  /** @param {{ noise?: boolean }} [options] @returns {Promise<SnapshotInfo>} */
  takeSnapshot(options = {}) {
    return this.http.json('POST', `${API_PREFIX}/snapshots`, options);
  }

  /** @returns {Promise<SnapshotList>} */
  listSnapshots() {
    return this.http.json('GET', `${API_PREFIX}/snapshots`);
  }

  /** @param {string} id @returns {Promise<SnapshotInfo>} */
  snapshot(id) {
    return this.http.json('GET', `${API_PREFIX}/snapshots/${encodeURIComponent(id)}`);
  }

  /**
   * Moves the head; the answer is the new head state.
   * @param {number} panRad @param {number} tiltRad @returns {Promise<HeadState>}
   */
  setHead(panRad, tiltRad) {
    return this.http.json('POST', `${API_PREFIX}/head`, { pan_rad: panRad, tilt_rad: tiltRad });
  }

  /**
   * Points the head at a world point; the answer is the new head state with `aim`
   * ({status: "aimed" | "out_of_limits", error_rad}).
   * @param {number[]} xyzM @returns {Promise<HeadState & { aim?: { status: string, error_rad: number } }>}
   */
  lookAt(xyzM) {
    return this.http.json('POST', `${API_PREFIX}/head`, { look_at_m: xyzM });
  }

  /**
   * Starts a selection on a snapshot with a rectangle (outside = background).
   * @param {string} snapshotId @param {SelectionRequest} request @returns {Promise<SelectionAnswer>}
   */
  startSelection(snapshotId, request) {
    return this.http.json('POST', `${API_PREFIX}/snapshots/${encodeURIComponent(snapshotId)}/selections`, request);
  }

  /**
   * Adds a stroke; a newer request on the same selection may answer this one with 409.
   * @param {string} id @param {Stroke} stroke @returns {Promise<SelectionAnswer>}
   */
  addStroke(id, stroke) {
    return this.http.json('POST', `${API_PREFIX}/selections/${encodeURIComponent(id)}/strokes`, stroke);
  }

  /**
   * Undo, redo or clear the strokes (each undoable itself except undo/redo).
   * @param {string} id @param {'undo' | 'redo' | 'clear'} op @returns {Promise<SelectionAnswer>}
   */
  editSelection(id, op) {
    return this.http.json('POST', `${API_PREFIX}/selections/${encodeURIComponent(id)}/${op}`, {});
  }

  /** @param {string} id @param {SegmentationMode} mode @returns {Promise<SelectionAnswer>} */
  setSelectionMode(id, mode) {
    return this.http.json('POST', `${API_PREFIX}/selections/${encodeURIComponent(id)}/mode`, { mode });
  }

  /** The latest answer, with its strokes. @param {string} id @returns {Promise<SelectionAnswer>} */
  selection(id) {
    return this.http.json('GET', `${API_PREFIX}/selections/${encodeURIComponent(id)}`);
  }

  /**
   * Queues a pick or a compliant action (state "queued"); 409 fit_pending / no_fit /
   * no_object / estop_engaged / action_infeasible, 429 queue_full, 400 invalid_field (a pixel
   * without depth: field "pixel").
   * @param {JobRequest} request @returns {Promise<Job>}
   */
  submitJob(request) {
    return this.http.json('POST', `${API_PREFIX}/jobs`, request);
  }

  /** Every job known, oldest first, and the e-stop. @returns {Promise<JobList>} */
  listJobs() {
    return this.http.json('GET', `${API_PREFIX}/jobs`);
  }

  /** @param {string} id @returns {Promise<Job>} */
  job(id) {
    return this.http.json('GET', `${API_PREFIX}/jobs/${encodeURIComponent(id)}`);
  }

  /** Lets an awaiting_confirmation job run. @param {string} id @returns {Promise<Job>} */
  confirmJob(id) {
    return this.http.json('POST', `${API_PREFIX}/jobs/${encodeURIComponent(id)}/confirm`, {});
  }

  /** Cancels a job that has not ended. @param {string} id @returns {Promise<Job>} */
  cancelJob(id) {
    return this.http.json('POST', `${API_PREFIX}/jobs/${encodeURIComponent(id)}/cancel`, {});
  }

  /** Engages the e-stop. @param {string} [reason] @returns {Promise<EStopState>} */
  engageEStop(reason) {
    return this.http.json('POST', `${API_PREFIX}/estop`, reason ? { reason } : {});
  }

  /** @returns {Promise<EStopState>} */
  releaseEStop() {
    return this.http.json('POST', `${API_PREFIX}/estop/release`, {});
  }

  // --- Facets and clearing (issue 5) --------------------------------------------------------

  /**
   * Segments a snapshot into facets and analyses them (404 unknown snapshot, 400 invalid_field).
   * @param {string} snapshotId @param {FacetsRequest} [request] @returns {Promise<FacetSet>}
   */
  computeFacets(snapshotId, request = {}) {
    return this.http.json('POST', `${API_PREFIX}/snapshots/${encodeURIComponent(snapshotId)}/facets`, request);
  }

  /** @param {string} id @returns {Promise<FacetSet>} */
  facetSet(id) {
    return this.http.json('GET', `${API_PREFIX}/facets/${encodeURIComponent(id)}`);
  }

  /** URL of one image of a facet set. @param {string} id @param {FacetImage} name */
  facetImageUrl(id, name) {
    return `${API_PREFIX}/facets/${encodeURIComponent(id)}/${name}`;
  }

  /** @returns {Promise<ClearingDoc>} */
  clearing() {
    return this.http.json('GET', `${API_PREFIX}/clearing`);
  }

  /** Starts the clearing task (paper 001, Fig. 9). @param {ClearingRequest} request @returns {Promise<ClearingDoc>} */
  startClearing(request) {
    return this.http.json('POST', `${API_PREFIX}/clearing`, request);
  }

  /** @returns {Promise<ClearingDoc>} */
  stopClearing() {
    return this.http.json('POST', `${API_PREFIX}/clearing/stop`, {});
  }

  // --- Fetch from the back row (issue 14; paper 002) ---------------------------------------

  /**
   * The table top and the objects on it, in rows, with eq. (1)'s strategy (404 unknown snapshot).
   * @param {string} snapshotId @returns {Promise<TableDoc>}
   */
  table(snapshotId) {
    return this.http.json('GET', `${API_PREFIX}/snapshots/${encodeURIComponent(snapshotId)}/table`);
  }

  /**
   * A spoken command (16-bit PCM mono WAV) on a snapshot's table: the phrase, whether the grammar
   * accepts it (a refused phrase is 200 with `reason`), the command and what it selects. 400
   * (field snapshot, audio, duration, sample_rate, channels), 404, 413 (over 1 MiB), 503 (no
   * speech model).
   * @param {string} snapshotId @param {ArrayBuffer | Blob} wav @returns {Promise<VoiceAnswer>}
   */
  voice(snapshotId, wav) {
    return this.http.upload(`${API_PREFIX}/voice?snapshot=${encodeURIComponent(snapshotId)}`, wav, 'audio/wav', 30000);
  }

  /** URL of an orbit view image. @param {ViewParams} p @returns {string} */
  viewUrl(p) {
    const q = new URLSearchParams({
      azimuth_deg: p.azimuth_deg.toFixed(1),
      elevation_deg: p.elevation_deg.toFixed(1),
      distance_m: p.distance_m.toFixed(3),
      width: String(Math.round(p.width)),
      height: String(Math.round(p.height)),
    });
    if (p.target) q.set('target', p.target.map((v) => v.toFixed(3)).join(','));
    if (p.facets_id && p.facet !== undefined) {
      q.set('facets_id', p.facets_id);
      q.set('facet', String(p.facet));
    }
    if (p.frames) q.set('frames', '1');
    return `${API_PREFIX}/view.jpg?${q}`;
  }

  /**
   * URL of one of a snapshot's files ("cloud.pcd", "color.jpg", ...).
   * @param {string} id @param {string} name
   */
  snapshotFileUrl(id, name) {
    return `${API_PREFIX}/snapshots/${encodeURIComponent(id)}/${name}`;
  }

  /** The last `limit` lines of the activity log, oldest first. @param {number} limit @returns {Promise<ActivityList>} */
  activity(limit) {
    return this.http.json('GET', `${API_PREFIX}/activity?limit=${limit}`);
  }

  /** Appends lines to the activity log. @param {LogEntry[]} entries @returns {Promise<{ added: number }>} */
  addActivity(entries) {
    return this.http.json('POST', `${API_PREFIX}/activity`, { entries });
  }

  /** URL of the head camera's MJPEG stream. */
  liveUrl() {
    return `${API_PREFIX}/live.mjpg`;
  }

  /** URL of the server-sent event stream. */
  eventsUrl() {
    return `${API_PREFIX}/events`;
  }
}
