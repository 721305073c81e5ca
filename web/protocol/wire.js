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
 * @property {{ height_m: number, size_m: [number, number] }} table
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

/** @typedef {{ name: string, joints: Joint[], head: HeadState }} RobotState */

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

/** SSE "hello": sent first on each connection. @typedef {{ server: string, session: string }} HelloEvent */
/** SSE "state": a partial state change. @typedef {{ robot?: { head?: HeadState } }} StateEvent */
/** SSE "dropped": events this client missed. @typedef {{ count: number }} DroppedEvent */
/** SSE "snapshot": a snapshot was taken. @typedef {SnapshotInfo} SnapshotEvent */

/** Names of the server-sent events. */
export const EVENTS = /** @type {const} */ (['hello', 'state', 'snapshot', 'dropped']);
