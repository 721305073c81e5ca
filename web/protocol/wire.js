// @ts-check
/**
 * @file The wire types of Tandem's HTTP API v1, mirrored from the server (the app module
 * registers these routes on backend/server). JSON is snake_case with unit suffixes.
 * Change this file and the server together.
 */

/** Prefix of every API route. */
export const API_PREFIX = '/api/v1';

/**
 * Every 4xx/5xx answer.
 * @typedef {{ error: { code: string, message: string, field: string | null } }} ApiErrorBody
 */

/** @typedef {{ api: string, server: string }} VersionInfo  GET /api/v1/version */

/**
 * @typedef {object} SceneObject
 * @property {string} name
 * @property {number} label  Id in the label image (0 is background).
 * @property {[number, number, number]} xyz_m  Position in the world frame, meters.
 * @property {[number, number, number, number]} rgba  Color, 0..1.
 * @property {string} material  "opaque" | "translucent" | "textured".
 */

/**
 * @typedef {object} Scene
 * @property {string} name
 * @property {{ height_m: number, size_m: [number, number], center_m?: [number, number, number] }} table
 * @property {SceneObject[]} objects
 */

/** @typedef {{ name: string, position: number, lower: number, upper: number }} Joint */

/**
 * @typedef {object} HeadState
 * @property {number} pan_rad
 * @property {number} tilt_rad
 * @property {[number, number]} pan_limits_rad
 * @property {[number, number]} tilt_limits_rad
 */

/**
 * A rigid pose: position in meters and unit quaternion (w, x, y, z). `X_AB` is frame B in A.
 * @typedef {{ xyz: [number, number, number], quat_wxyz: [number, number, number, number] }} Pose
 */

/** @typedef {{ name: string, joints: Joint[], head: HeadState, X_WC?: Pose }} RobotState */

/**
 * Pinhole intrinsics of the head camera, pixels.
 * @typedef {{ width: number, height: number, fx_px: number, fy_px: number, cx_px: number, cy_px: number }} CameraIntrinsics
 */

/**
 * GET /api/v1/state
 * @typedef {object} WorkstationState
 * @property {Scene} scene
 * @property {RobotState} robot
 * @property {CameraIntrinsics} camera
 * @property {'sim' | 'recorded'} source
 * @property {string} renderer
 */

/**
 * @typedef {object} SnapshotUrls
 * @property {string} color    JPEG.
 * @property {string} depth    False-colour PNG.
 * @property {string} depth16  16-bit PNG, millimetres.
 * @property {string} labels   Label PNG (simulation only).
 * @property {string} cloud    Organized PCD.
 */

/**
 * POST /api/v1/snapshots (201), GET /api/v1/snapshots/{id}
 * @typedef {object} SnapshotInfo
 * @property {string} id
 * @property {number} time_unix_ms
 * @property {number} width
 * @property {number} height
 * @property {'sim' | 'recorded'} source
 * @property {SnapshotUrls} urls
 * @property {{ fx_px: number, fy_px: number, cx_px: number, cy_px: number }} [intrinsics]
 *   Only in the full answer (POST, GET by id), not in the list.
 * @property {Pose} [X_WC]  The camera's optical frame in the world (x right, y down, z forward).
 */

/** @typedef {{ snapshots: SnapshotInfo[] }} SnapshotList  GET /api/v1/snapshots */

/** @typedef {{ noise?: boolean }} SnapshotRequest  POST /api/v1/snapshots body */

/** @typedef {{ pan_rad: number, tilt_rad: number }} HeadCommand  POST /api/v1/head body */

/**
 * Query of GET /api/v1/view.jpg: a free orbit view of robot and scene.
 * @typedef {object} ViewParams
 * @property {number} azimuth_deg    Around the world Z axis, from +X.
 * @property {number} elevation_deg  Above the XY plane, -89..89.
 * @property {number} distance_m     Eye to target.
 * @property {number} width          Pixels.
 * @property {number} height         Pixels.
 * @property {[number, number, number]=} target  World point looked at, meters.
 */

// --- Interactive selection (issue 3) ------------------------------------------------------

/** @typedef {'color' | 'range' | 'color+range'} SegmentationMode */

/** Pixels, integers, x/y the top-left corner. @typedef {{ x: number, y: number, width: number, height: number }} PixelRect */

/**
 * A brush stroke: pixel centers at integers; radius 0 paints single pixels.
 * @typedef {{ label: 'fg' | 'bg', radius_px: number, points: [number, number][] }} Stroke
 */

/**
 * One ring of the mask's outline in pixel-edge coordinates (pixel (u, v) spans
 * [u, u + 1] x [v, v + 1]); holes run inside outer rings.
 * @typedef {{ hole: boolean, points: [number, number][] }} OutlineRing
 */

/**
 * Where the server's time went, milliseconds.
 * @typedef {object} SelectionTiming
 * @property {number} queue    Waiting for the worker.
 * @property {number} prepare  Segmenter: graph set-up.
 * @property {number} model    Segmenter: color/range models.
 * @property {number} flow     Segmenter: max-flow.
 * @property {number} segment  Segmenter in all.
 * @property {number} outline  Contour, area, bbox.
 * @property {number} fit      Model fit, run after the answer (0 while pending; not in total).
 * @property {number} total    Service call to answer.
 */

/**
 * A grasp of the fitted model, in the world.
 * @typedef {object} WireGrasp
 * @property {Pose} X_WG  Gripper frame: +x approach, +y closing axis.
 * @property {[number, number, number]} approach  Unit approach direction in W.
 * @property {number} width_m
 * @property {number} score
 */

/**
 * The object model fitted to the selection's 3D points.
 * @typedef {object} FittedModel
 * @property {'ok' | 'no_fit' | 'error'} status
 * @property {string} model  Name in the object database; empty without a fit.
 * @property {Pose} X_WO
 * @property {number} fitness  Higher is better.
 * @property {WireGrasp[]} grasps
 * @property {number} fit_ms  Time of the fit on the server.
 * @property {string} [message]  Why, when status is not "ok".
 */

/**
 * The answers do not wait for the fit: "pending" until the SSE event "selection_fit" (or a
 * later GET /api/v1/selections/{id}) brings the FittedModel.
 * @typedef {FittedModel | { status: 'pending' }} SelectionFit
 */

/**
 * Every selection route's answer: POST /api/v1/snapshots/{id}/selections (201),
 * POST /api/v1/selections/{id}/strokes | undo | redo | clear | mode, GET /api/v1/selections/{id}.
 * @typedef {object} SelectionAnswer
 * @property {string} id
 * @property {string} snapshot_id
 * @property {number} revision     1 after start, +1 per operation.
 * @property {'start' | 'stroke' | 'undo' | 'redo' | 'clear' | 'mode'} operation
 * @property {PixelRect} rect
 * @property {SegmentationMode} mode
 * @property {number} stroke_count
 * @property {boolean} can_undo
 * @property {boolean} can_redo
 * @property {'ok' | 'cancelled' | 'no_background' | 'empty'} status
 * @property {number} area_px
 * @property {PixelRect | null} bbox
 * @property {OutlineRing[]} outline
 * @property {boolean} outline_truncated  When true, draw mask_url instead.
 * @property {string} mask_url  PNG, 255 = object.
 * @property {boolean} refined    Reused the previous models and flow.
 * @property {number} iterations
 * @property {boolean} from_history  Undo/redo answered without segmenting.
 * @property {SelectionTiming} timing_ms
 * @property {SelectionFit | null} fit
 * @property {Stroke[]} [strokes]  Only from start and GET.
 */

/**
 * POST /api/v1/snapshots/{id}/selections body.
 * @typedef {{ rect: PixelRect, mode?: SegmentationMode, strokes?: Stroke[] }} SelectionRequest
 */

/** SSE "hello": sent first on each connection. @typedef {{ server: string, session: string }} HelloEvent */
/** SSE "state": a partial state change. @typedef {{ robot?: { head?: HeadState } }} StateEvent */
/** SSE "dropped": events this client missed. @typedef {{ count: number }} DroppedEvent */
/** SSE "snapshot": a snapshot was taken. @typedef {SnapshotInfo} SnapshotEvent */
/**
 * SSE "selection_fit": the background fit of one revision of a selection finished (null: no
 * fit was attempted).
 * @typedef {{ id: string, snapshot_id: string, revision: number, fit: FittedModel | null }} SelectionFitEvent
 */

/** Names of the server-sent events. */
export const EVENTS = /** @type {const} */ (['hello', 'state', 'snapshot', 'selection_fit', 'dropped']);
