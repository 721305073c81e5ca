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

/**
 * A joint of the robot (radians or meters); `jog`: the joint jog moves it (arm and torso).
 * @typedef {{ name: string, position: number, lower: number, upper: number, jog?: boolean }} Joint
 */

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
 * GET /api/v1/world: what the robot perceived from its own camera (issue 12), never the
 * simulator's truth.
 * @typedef {object} PerceivedWorld
 * @property {{ source: string, height_m: number, extent_m: number[], centroid_m: number[], inliers: number, snapshot_id: string }[]} supports
 * @property {{ id: number, model: string, xyz_m: number[], fitness: number, snapshot_id: string }[]} objects
 * @property {{ voxel_m: number, occupied_voxels: number, known_voxels: number }} occupancy
 * @property {number} snapshots  Snapshots integrated so far.
 */

/**
 * GET /api/v1/state
 * @typedef {object} WorkstationState
 * @property {Scene} scene
 * @property {RobotState} robot
 * @property {CameraIntrinsics} camera
 * @property {'sim' | 'recorded'} source
 * @property {string} renderer
 * @property {boolean} [robot_jobs]  Whether this server runs robot jobs (the /jobs and /estop routes).
 * @property {EStopState | null} [estop]  Null without robot jobs.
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
 * @property {string=} facets_id  With `facet`: draw that facet's COG and axes (issue 5).
 * @property {number=} facet
 * @property {boolean=} frames  Draw the world's and the robot's frames (base, tool, camera) as axes.
 */

/**
 * A line of the activity log (GET/POST /api/v1/activity), kept by the server.
 * @typedef {{ time_ms: number, text: string, tone: 'info' | 'ok' | 'warn' | 'bad' }} LogEntry
 */
/** @typedef {{ entries: LogEntry[] }} ActivityList */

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
 * @property {string} [kind]  "side", "top", "rim", "edge" (the object database's grasp kinds).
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
 * @property {boolean} [polishing]  The refinement's model iteration follows: SSE
 *   "selection_polished" brings this revision's settled mask.
 * @property {boolean} [polished]   That settled answer.
 * @property {SelectionTiming} timing_ms
 * @property {SelectionFit | null} fit
 * @property {Stroke[]} [strokes]  Only from start and GET.
 */

/**
 * POST /api/v1/snapshots/{id}/selections body.
 * @typedef {{ rect: PixelRect, mode?: SegmentationMode, strokes?: Stroke[] }} SelectionRequest
 */

// --- Robot jobs (issue 4) -----------------------------------------------------------------

/**
 * Where a job is; done, failed and cancelled are terminal.
 * @typedef {'queued' | 'planning' | 'awaiting_confirmation' | 'running' | 'done' | 'failed' | 'cancelled'} JobStateName
 */

/**
 * The plan a confirm_first job shows before it runs (the 3D view draws it meanwhile).
 * @typedef {object} JobPreview
 * @property {string} status  "planned", or why it cannot run ("unreachable", ...).
 * @property {string} reason
 * @property {number} grasp_index
 * @property {string} grasp_kind
 * @property {number} grasps_tried
 * @property {boolean} [drive_first]  Out of reach from where the base stands: the base drives near the object first, then the pick is planned (no tool path yet).
 * @property {[number, number, number]} grasp_xyz_m  Tool frame origin at the grasp, world.
 * @property {[number, number, number][]} tool_path_m  Tool origin along pre-grasp, approach and lift, world.
 * @property {number} plan_ms
 */

/**
 * One stage of a pick as it ran.
 * @typedef {{ name: string, status: string, reason: string, plan_ms: number, execute_s: number, object_xyz_m: [number, number, number] }} PickStageOutcome
 */

/**
 * A pick judged by physics.
 * @typedef {object} PickOutcome
 * @property {string} status   "success" or the first failure ("unreachable", "grasp_failed", ...).
 * @property {boolean} success
 * @property {boolean} lifted  At least 5 cm above the table, in the gripper.
 * @property {boolean} placed  Within 3 cm of the target (upright if it started upright).
 * @property {string} reason
 * @property {[number, number]} place_target_xy_m
 * @property {number} [place_error_m]
 * @property {{ minor: number, major: number }} collisions  Paper 003's counts.
 * @property {PickStageOutcome[]} stages
 * @property {number} sim_time_s
 * @property {number} wall_s
 */

/**
 * POST /api/v1/jobs (201), GET /api/v1/jobs/{id}, SSE "job" (on every change).
 * @typedef {object} Job
 * @property {string} id  "job-0001", ...
 * @property {'pick' | 'compliant' | 'motion' | 'fetch'} kind  "compliant": a grasp, push or pull on a facet or pixel (issue 5);
 *   "motion": a recovery motion (home, gripper, joint jog; issue 9); "fetch": paper 002's fetch from the back row (issue 14).
 * @property {JobStateName} state
 * @property {number} [seq]  Grows with every change of this job: the copy with the larger one is newer.
 * @property {string} stage  Picks: pregrasp, approach, close, lift, carry, lower, release, retreat, home; compliant
 *   jobs: the phase (launch, guarded_move, close, lift, transport, drop, push, retreat, home); motions: their one
 *   stage; "" before it runs. A failed job's stage is where it failed (`failed_stage`).
 * @property {string[]} [stages]  The job's stages in order ("lift 4/9" counts in it).
 * @property {string} [failed_stage]  Where a failed job failed ("" otherwise).
 * @property {string} [recovery_stage]  After a failure: the recovery move running now (release, retreat, home), "" when none.
 * @property {string[]} [recovered]  The recovery moves that ran after the failure.
 * @property {MotionRequest | null} [motion]  Motion jobs: what moves.
 * @property {number} progress  0..1 over the whole job.
 * @property {number} sim_time_s
 * @property {string} message  Why it was cancelled or failed.
 * @property {string} object
 * @property {string} origin  The selection id it came from, "cli", ...
 * @property {boolean} confirm_first
 * @property {boolean} fitted  Picks at the fitted pose (from a selection).
 * @property {number | null} grasp
 * @property {[number, number] | null} place_xy_m
 * @property {number} created_unix_ms
 * @property {number} started_unix_ms
 * @property {number} finished_unix_ms
 * @property {JobPreview | null} preview
 * @property {PickOutcome | CompliantOutcome | FetchOutcome | null} outcome  PickOutcome for kind "pick", CompliantOutcome for "compliant",
 *   FetchOutcome for "fetch".
 * @property {FetchJobRequest | null} [fetch]  Fetch jobs: what was asked (the target's and the blocker's words as the server read them).
 * @property {CompliantActionKind} [action]  Compliant jobs: what the robot does.
 * @property {[number, number, number]} [target_m]  Compliant jobs: the facet's COG or the pixel's 3D point, world, m.
 * @property {FacetRef | null} [facet]  Compliant jobs: the facet acted on; null for "act here" on a pixel.
 */

/**
 * POST /api/v1/jobs body: exactly one of selection_id, object, facet and pixel; facet and
 * pixel need `action` (compliant jobs, issue 5).
 * A recovery motion (issue 9, item 6): home the arm (planned, collision-checked), open or close
 * the gripper, or jog one joint by delta_rad (slow, limit- and collision-checked).
 * @typedef {{ kind: 'home' } | { kind: 'gripper', open: boolean } | { kind: 'jog', joint: string, delta_rad: number }} MotionRequest
 */
/**
 * @typedef {object} JobRequest
 * @property {MotionRequest} [motion]  A recovery motion instead of a pick.
 * @property {FetchJobRequest} [fetch]  Paper 002's fetch from the back row: runs at once (no preview).
 * @property {string} [selection_id]  Pick the object its fit stands for, at the fitted pose.
 * @property {string} [object]        A scene object by name.
 * @property {FacetRef} [facet]       Act on a facet of a facet set: 409 action_infeasible (field "action",
 *   the facet action's reason) when that action is not feasible there.
 * @property {PixelRef} [pixel]       "Act here": on the 3D point of a snapshot pixel; 400 (field "pixel") without depth.
 * @property {CompliantActionKind} [action]
 * @property {number} [grasp]         Index into the selection fit's grasps.
 * @property {[number, number]} [place_xy_m]  Where to put it on the table; left out: put it back.
 * @property {boolean} [confirm_first]  Plan, then wait for POST .../confirm (default true).
 */

// --- Facets and compliant actions (issue 5; paper 001) -------------------------------------

/** @typedef {'grasp' | 'push' | 'pull'} CompliantActionKind */

/** A facet of a facet set. @typedef {{ facets_id: string, id: number }} FacetRef */

/** A snapshot pixel (pixel centers at integers). @typedef {{ snapshot_id: string, u: number, v: number }} PixelRef */

/**
 * One phase of a compliant action as it ran.
 * @typedef {{ name: string, status: string, reason: string, sim_time_s: number, peak_force_N?: number }} CompliantPhase
 */

/**
 * A grasp, push or pull judged by physics.
 * @typedef {object} CompliantOutcome
 * @property {string} status  "success" or the first failure.
 * @property {boolean} [success]
 * @property {string} reason
 * @property {CompliantActionKind} action
 * @property {string | null} object  The scene object it acted on (sim); "" or null when none.
 * @property {boolean} lifted
 * @property {boolean} in_bin
 * @property {number} object_moved_m
 * @property {number} contact_force_N  At the guarded move's stop.
 * @property {number} [contact_height_m]
 * @property {number} [peak_support_force_N]
 * @property {number} [plan_ms]
 * @property {CompliantPhase[]} phases
 * @property {number} sim_time_s
 * @property {number} wall_s
 */

/** One action the facet offers, and why not when it is not feasible. @typedef {{ kind: CompliantActionKind, feasible: boolean, reason: string }} FacetAction */

/**
 * A facet (paper 001, section 4): pixels are image coordinates (centers at integers), 3D in
 * the world frame, meters.
 * @typedef {object} Facet
 * @property {number} id  k in labels16.png.
 * @property {number} pixel_count
 * @property {[number, number, number, number]} bbox_px  u0, v0, u1, v1 (inclusive).
 * @property {[number, number]} centroid_px
 * @property {[number, number, number]} color_rgb  Its color in facets.png.
 * @property {[number, number, number]} cog_m
 * @property {[number, number] | null} cog_px  Null when it projects behind the camera.
 * @property {[[number, number, number], [number, number, number], [number, number, number]]} axes
 *   Principal, secondary, tertiary (world unit vectors).
 * @property {([number, number] | null)[]} axes_px  Image point of cog + 0.05 m * axis i (null: behind the camera).
 * @property {[number, number, number]} extent_m  Along each axis.
 * @property {[number, number, number]} normal
 * @property {number} cog_height_m  Above the support.
 * @property {number} top_height_m
 * @property {number} grasp_width_m
 * @property {boolean} is_support  The supporting surface: no actions, not drawn in facets.png.
 * @property {boolean} [in_work_area]  On the support and within the arm's reach; false: the wall, the floor,
 *   the table's edge, out of reach (the page hides these unless "all" is on).
 * @property {string} [work_area_reason]  Why a facet is out of the work area.
 * @property {number} [finger_conflicts]  Points of other facets where a grasp's fingers go down.
 * @property {number | null} [crowded_by]  The facet most of those points belong to (a crowded grasp is not offered).
 * @property {string | null} object  Simulation only: the scene object most of its pixels show.
 * @property {FacetAction[]} actions
 */

/**
 * POST /api/v1/snapshots/{id}/facets (201), GET /api/v1/facets/{id}.
 * @typedef {object} FacetSet
 * @property {string} id  "facets-0003".
 * @property {string} snapshot_id
 * @property {number} width
 * @property {number} height
 * @property {{ n: [number, number, number], d: number, source: 'table' | 'ransac' | 'operator' }} support
 *   The support plane n·x + d = 0, world.
 * @property {Record<string, number>} timings_ms  edges, normals, overlay, mean_shift, regions, analysis, total.
 * @property {Record<string, string>} [images]  URL of each image (facets, labels16, edges, normals, overlay, mean_shift).
 * @property {Facet[]} facets
 */

/**
 * POST /api/v1/snapshots/{id}/facets body (all optional).
 * @typedef {object} FacetsRequest
 * @property {[[number, number], [number, number], [number, number]]} [support_points_px]
 *   Three pixels on the supporting surface (paper 001, 5.1).
 * @property {number} [depth_jump_m]  Discontinuity threshold (default 0.02).
 * @property {number} [min_facet_px]
 */

/** The images of a facet set: GET /api/v1/facets/{id}/{name}. */
export const FACET_IMAGES = /** @type {const} */ (['facets.png', 'labels16.png', 'edges.png', 'normals.png', 'overlay.png', 'mean_shift.png']);
/** @typedef {typeof FACET_IMAGES[number]} FacetImage */

/** "stopping": Stop was asked; the current action is being cancelled. @typedef {'idle' | 'running' | 'stopping' | 'done' | 'stopped'} ClearingStateName */

/**
 * One action of the clearing task.
 * @typedef {object} ClearingRecord
 * @property {number} n  1-based.
 * @property {string} facets_id
 * @property {number} facet
 * @property {number} [facets_on_table]  Object facets seen when it was chosen.
 * @property {CompliantActionKind} action
 * @property {string} [job_id]
 * @property {string | null} object  What physics says it acted on ("" or null: nothing).
 * @property {string} status  The compliant outcome's status ("success", ...).
 * @property {string} [reason]
 * @property {number} time_s  Perception, planning and motion of this action.
 * @property {number} [perception_ms]
 * @property {number} [sim_time_s]
 */

/**
 * GET /api/v1/clearing, POST /api/v1/clearing, SSE "clearing" (paper 001, Fig. 9).
 * @typedef {object} ClearingDoc
 * @property {ClearingStateName} state
 * @property {number} [seq]  Grows with every change of the task (across runs): the newest doc wins.
 * @property {string} [message]  Why it ended.
 * @property {ClearingRecord[]} actions
 * @property {number} remaining_facets  Object facets in the latest detection (-1 before any).
 * @property {string | null} facets_id  The latest facet set ("" before any).
 * @property {string} [snapshot_id]
 * @property {number} [elapsed_s]
 */

/**
 * POST /api/v1/clearing body. auto: the robot picks the next facet itself (largest feasible grasp, else push).
 * @typedef {{ max_actions?: number, mode: 'auto' | 'operator' }} ClearingRequest
 */

// --- Fetch from the back row (issue 14; paper 002) -----------------------------------------

/**
 * POST /api/v1/jobs {"fetch": ...}: the target named by its words (a row front/back, a color, a
 * kind box/bottle, in any order; "row" and "the" are ignored), the front object it stands
 * behind when it is hidden (strategy 3), the strategy (left out: eq. (1) on the table height).
 * @typedef {{ target: string, behind?: string | null, strategy?: FetchStrategy | null }} FetchJobRequest
 */

/** Paper 002's strategies: 1 reach over and rotate, 2 remove the blocker first, 3 look behind it. @typedef {1 | 2 | 3} FetchStrategy */

/** @typedef {'front' | 'back'} TableRowName */

/**
 * An object on the table as GET /api/v1/snapshots/{id}/table found it; ids are the pixel values
 * of table_labels.png.
 * @typedef {object} TableObject
 * @property {number} id  1..255.
 * @property {TableRowName} row
 * @property {string} color  A color word ("yellow").
 * @property {'box' | 'bottle'} kind
 * @property {[number, number, number]} centroid_m  World, m.
 * @property {{ height: number, length: number, width: number }} size_m
 * @property {number} points
 * @property {[number, number, number, number]} bbox  x, y, width, height, pixels.
 */

/**
 * GET /api/v1/snapshots/{id}/table: the table top and the objects on it, in rows (paper 002).
 * @typedef {object} TableDoc
 * @property {string} snapshot
 * @property {boolean} table_found
 * @property {string} reason  Why not, when no table was found.
 * @property {number | null} table_height_m
 * @property {number | null} neck_angle_rad  Eq. (2).
 * @property {FetchStrategy | null} strategy  Eq. (1) on the table height.
 * @property {number} table_inliers
 * @property {number | null} row_split_m  Front row before it, back row behind it (distance from the robot).
 * @property {number} width
 * @property {number} height
 * @property {TableObject[]} objects
 * @property {Record<string, number>} blocking  Back object id -> the front object id in front of it.
 * @property {string[]} grammar_words  The words the voice grammar offers on this table.
 * @property {{ overlay: string, labels: string }} urls  table.png (grey, rows tinted), table_labels.png (8-bit ids).
 * @property {Record<string, number>} timing_ms
 */

/**
 * A recognised command: select an object or a row, pick (fetch) it, cancel, choose a strategy.
 * @typedef {object} VoiceCommand
 * @property {'select' | 'pick' | 'cancel' | 'strategy'} kind
 * @property {string} target  select / pick: the object's words ("back row yellow bottle", "front row").
 * @property {string} behind  pick: the front object it stands behind ("" when none).
 * @property {number} strategy  strategy: 1, 2 or 3.
 */

/**
 * What the command's words select on the snapshot's table: `query` as the server reads the
 * words ("back yellow bottle", "front object"), the objects they name, the front objects the
 * `behind` words name; `error` instead when the words do not read as an object.
 * @typedef {object} VoiceSelection
 * @property {string} query
 * @property {number[]} object_ids
 * @property {number[]} [behind_ids]
 * @property {TableRowName | null} [row]
 * @property {string} [behind]
 * @property {string} [error]
 */

/** A recognised word and where it lies in the audio. @typedef {{ word: string, start_s: number, end_s: number }} VoiceWord */

/**
 * POST /api/v1/voice?snapshot=ID (body: 16-bit PCM mono WAV): the phrase heard, whether it
 * is one the grammar accepts (a refused one is 200 too, with `reason`), the command and what
 * it selects. 400 (field snapshot, audio, duration, sample_rate, channels), 404, 413 (over
 * 1 MiB), 503 (no speech model).
 * @typedef {object} VoiceAnswer
 * @property {string} snapshot
 * @property {string} phrase
 * @property {boolean} accepted
 * @property {string} reason
 * @property {VoiceWord[]} words
 * @property {number} open_gap_per_frame
 * @property {number} unexplained_fraction
 * @property {number} audio_s
 * @property {number} decode_ms
 * @property {VoiceCommand | null} command
 * @property {VoiceSelection | null} selection
 */

/**
 * A fetch judged by physics (paper 002).
 * @typedef {object} FetchOutcome
 * @property {string} status  "success" or the first failure ("target_not_found", ...).
 * @property {boolean} success
 * @property {string} reason
 * @property {number | null} table_height_m
 * @property {number} strategy  The one that ran.
 * @property {boolean} strategy_auto  Chosen by eq. (1).
 * @property {boolean} lifted
 * @property {boolean} placed
 * @property {string} object  The scene object lifted (simulation).
 * @property {{ minor: number, major: number, total: number }} collisions
 * @property {{ name: string, status: string, reason: string, wall_s: number, sim_time_s: number }[]} stages
 * @property {number} sim_time_s
 * @property {number} wall_s
 */

/** GET/POST /api/v1/estop, SSE "estop". @typedef {{ engaged: boolean, reason?: string }} EStopState */

/** GET /api/v1/jobs: every job known, oldest first. @typedef {{ jobs: Job[], estop: EStopState }} JobList */

/** SSE "hello": sent first on each connection. @typedef {{ server: string, session: string }} HelloEvent */
/** SSE "state": a partial state change. @typedef {{ robot?: { head?: HeadState } }} StateEvent */
/** SSE "dropped": events this client missed. @typedef {{ count: number }} DroppedEvent */
/** SSE "clearing": the clearing task changed. @typedef {ClearingDoc} ClearingEvent */
/** SSE "snapshot": a snapshot was taken. @typedef {SnapshotInfo} SnapshotEvent */
/**
 * SSE "selection_fit": the background fit of one revision of a selection finished (null: no
 * fit was attempted).
 * @typedef {{ id: string, snapshot_id: string, revision: number, fit: FittedModel | null }} SelectionFitEvent
 */

/**
 * SSE "selection_polished": a refinement's model iteration finished after its answer; the
 * selection's answer for that revision, settled (no strokes).
 * @typedef {SelectionAnswer} SelectionPolishedEvent
 */

/** Names of the server-sent events. */
export const EVENTS = /** @type {const} */ (['hello', 'state', 'snapshot', 'selection_fit', 'selection_polished', 'job', 'estop', 'clearing', 'dropped']);
