// @ts-check
// The field of the run view: a 2-D canvas with the field's lines, goals and landmarks, the
// robots (team colour, number, heading, the camera's field of view), the true ball, every
// robot's ball estimate with its standard deviation and, when asked, the selected robot's
// ball-model particles. It draws on every animation frame, moving
// the robots and the ball smoothly between the two newest frames while the game runs, and lets
// the user drag the ball or a robot (reported on release) and click a robot to select it.

const ROBOT_RADIUS = 110;     // mm, the drawing's (the physics disc is a little smaller)
const BALL_RADIUS = 43;       // mm
const FOV_RANGE = 1400;       // mm, how far the field-of-view wedge is drawn
const PICK_RADIUS = 180;      // mm, how near a press must be to grab a robot or the ball
const TEAM_COLOURS = { blue: "#1f5fbf", red: "#c62828" };

/**
 * @typedef {{x: number, y: number}} Point
 * @typedef {{kind: "ball"} | {kind: "robot", robot: number}} Target
 * @typedef {{field: any, robots: {team: string, number: number}[], camera: {hfov: number}}} Table
 */

export class FieldView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {{onSelect: (robot: number|null) => void, onPlace: (target: Target, at: Point, angle: number|null) => void,
   *          onDragStart: () => void}} handlers
   */
  constructor(canvas, handlers) {
    this.canvas = canvas;
    this.handlers = handlers;
    /** @type {Table|null} */
    this.table = null;
    /** @type {any} the newest frame */
    this.frame = null;
    /** @type {any} the frame before it, and when the newest arrived (for moving smoothly) */
    this._previous = null;
    this._arrived = 0;
    this._interval = 32;
    /** @type {number|null} */
    this.selected = null;
    this.showEstimates = true;
    /** @type {{target: Target, at: Point, moved: boolean}|null} */
    this._drag = null;
    this.draws = 0;
    /** @type {HTMLCanvasElement|null} the field without robots and ball, and the size it is for */
    this._background = null;
    this._backgroundKey = "";
    canvas.addEventListener("pointerdown", (e) => this._down(e));
    canvas.addEventListener("pointermove", (e) => this._move(e));
    canvas.addEventListener("pointerup", (e) => this._up(e));
    const loop = () => { this.draw(); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  }

  /** @param {Table} table */
  setTable(table) {
    this.table = table;
    this._background = null;
    this.frame = null;
    this._previous = null;
  }

  /** A new frame from the server; `smooth` moves towards it over one frame interval. @param {any} frame @param {boolean} smooth */
  setFrame(frame, smooth) {
    const now = performance.now();
    if (smooth && this.frame && frame.frame > this.frame.frame) {
      this._interval = Math.min(100, Math.max(8, now - this._arrived));
      this._previous = this.frame;
    } else {
      this._previous = null;
    }
    this._arrived = now;
    this.frame = frame;
  }

  // -- coordinates ------------------------------------------------------------------------------
  _scale() {
    const carpet = this.table?.field.carpet ?? [6000, 4000];
    const rect = this.canvas.getBoundingClientRect();
    const s = Math.min(rect.width / carpet[0], rect.height / carpet[1]);
    return { s, cx: rect.width / 2, cy: rect.height / 2, rect };
  }

  /** @param {PointerEvent} event @returns {Point} world mm */
  _world(event) {
    const { s, cx, cy, rect } = this._scale();
    return { x: (event.clientX - rect.left - cx) / s, y: -(event.clientY - rect.top - cy) / s };
  }

  /** @param {Point} p @returns {Target|null} */
  _pick(p) {
    const f = this.frame;
    if (!f) return null;
    let best = null, bestD = PICK_RADIUS;
    const d = Math.hypot(f.ball[0] - p.x, f.ball[1] - p.y);
    if (d < bestD) { best = /** @type {Target} */ ({ kind: "ball" }); bestD = d; }
    f.robots.forEach((/** @type {any[]} */ r, /** @type {number} */ i) => {
      const dr = Math.hypot(r[0] - p.x, r[1] - p.y);
      if (dr < bestD) { best = { kind: "robot", robot: i }; bestD = dr; }
    });
    return best;
  }

  // -- pointer ----------------------------------------------------------------------------------
  /** @param {PointerEvent} event */
  _down(event) {
    const at = this._world(event);
    const target = this._pick(at);
    if (!target) { this.handlers.onSelect(null); return; }
    this.canvas.setPointerCapture(event.pointerId);
    this._drag = { target, at, moved: false };
  }

  /** @param {PointerEvent} event */
  _move(event) {
    const drag = this._drag;
    if (!drag) {
      this.canvas.style.cursor = this._pick(this._world(event)) ? "grab" : "";
      return;
    }
    const at = this._world(event);
    if (!drag.moved && Math.hypot(at.x - drag.at.x, at.y - drag.at.y) > 30) {
      drag.moved = true;
      this.handlers.onDragStart();
    }
    if (drag.moved) drag.at = at;
  }

  /** @param {PointerEvent} event */
  _up(event) {
    const drag = this._drag;
    this._drag = null;
    if (!drag) return;
    if (!drag.moved) {
      if (drag.target.kind === "robot") this.handlers.onSelect(drag.target.robot);
      return;
    }
    this.handlers.onPlace(drag.target, this._world(event), null);
  }

  // -- drawing ----------------------------------------------------------------------------------
  draw() {
    const canvas = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const { s, cx, cy, rect } = this._scale();
    const w = Math.round(rect.width * dpr), h = Math.round(rect.height * dpr);
    if (w === 0 || h === 0) return;   // the panel is hidden
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    const ctx = /** @type {CanvasRenderingContext2D} */ (canvas.getContext("2d"));
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    if (!this.table) return;
    // The field itself is drawn once per size into a canvas of its own, then copied.
    const key = `${w}x${h}`;
    if (this._backgroundKey !== key || !this._background) {
      this._background = document.createElement("canvas");
      this._background.width = w;
      this._background.height = h;
      const bg = /** @type {CanvasRenderingContext2D} */ (this._background.getContext("2d"));
      bg.setTransform(dpr * s, 0, 0, -dpr * s, dpr * cx, dpr * cy);
      this._drawField(bg, s);
      this._backgroundKey = key;
    }
    ctx.drawImage(this._background, 0, 0);
    // World mm -> CSS pixels, y up.
    ctx.setTransform(dpr * s, 0, 0, -dpr * s, dpr * cx, dpr * cy);
    const frame = this.frame;
    if (frame) this._drawFrame(ctx, frame, s);
    this.draws++;
  }

  /** @param {CanvasRenderingContext2D} ctx @param {number} s */
  _drawField(ctx, s) {
    const f = /** @type {Table} */ (this.table).field;
    ctx.fillStyle = "#2e7d32";
    ctx.fillRect(-f.carpet[0] / 2, -f.carpet[1] / 2, f.carpet[0], f.carpet[1]);
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 2 / s;
    ctx.beginPath();
    for (const [x1, y1, x2, y2] of f.lines) { ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); }
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(0, 0, f.centre_circle_radius, 0, 2 * Math.PI);
    ctx.stroke();
    const gx = f.length / 2, gw = f.goal_width / 2;
    ctx.fillStyle = "#f2c500";   // goal at +x
    ctx.fillRect(gx, -gw, f.goal_depth, 2 * gw);
    ctx.fillStyle = "#29b6f6";   // goal at -x
    ctx.fillRect(-gx - f.goal_depth, -gw, f.goal_depth, 2 * gw);
    for (const [name, x, y] of f.landmarks) {
      if (!String(name).startsWith("beacon")) continue;
      ctx.fillStyle = "#f48fb1";
      ctx.beginPath();
      ctx.arc(x, y, 50, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  /** @param {CanvasRenderingContext2D} ctx @param {any} frame @param {number} s */
  _drawFrame(ctx, frame, s) {
    const table = /** @type {Table} */ (this.table);
    const prev = this._previous;
    const k = prev ? Math.min(1, (performance.now() - this._arrived) / this._interval) : 1;
    /** @param {number} a @param {number} b */
    const mix = (a, b) => a + (b - a) * k;
    /** @param {number} a @param {number} b */
    const mixAngle = (a, b) => a + Math.atan2(Math.sin(b - a), Math.cos(b - a)) * k;
    const drag = this._drag?.moved ? this._drag : null;
    const hfov = table.camera.hfov;
    // Ball estimates under everything else.
    if (this.showEstimates) {
      frame.robots.forEach((/** @type {any[]} */ r, /** @type {number} */ i) => {
        const est = r[5];
        if (!est) return;
        const colour = TEAM_COLOURS[/** @type {"blue"|"red"} */ (table.robots[i].team)] ?? "#444";
        ctx.strokeStyle = colour;
        ctx.fillStyle = colour + "33";
        ctx.lineWidth = (i === this.selected ? 2.5 : 1) / s;
        ctx.beginPath();
        ctx.arc(est[0], est[1], Math.max(est[2], 20), 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      });
    }
    frame.robots.forEach((/** @type {any[]} */ r, /** @type {number} */ i) => {
      const p = prev?.robots[i];
      let x = p ? mix(p[0], r[0]) : r[0], y = p ? mix(p[1], r[1]) : r[1];
      const angle = p ? mixAngle(p[2], r[2]) : r[2];
      if (drag?.target.kind === "robot" && drag.target.robot === i) ({ x, y } = drag.at);
      const info = table.robots[i];
      const colour = TEAM_COLOURS[/** @type {"blue"|"red"} */ (info.team)] ?? "#444";
      const penalized = r[4] & 1, fallen = r[4] & 2;
      // the camera's field of view
      const look = angle + r[3];
      ctx.fillStyle = "rgba(255,255,255,0.12)";
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.arc(x, y, FOV_RANGE, look - hfov / 2, look + hfov / 2);
      ctx.closePath();
      ctx.fill();
      ctx.globalAlpha = penalized ? 0.4 : 1;
      ctx.fillStyle = colour;
      ctx.beginPath();
      ctx.arc(x, y, ROBOT_RADIUS, 0, 2 * Math.PI);
      ctx.fill();
      ctx.strokeStyle = i === this.selected ? "#ffb300" : "#ffffff";
      ctx.lineWidth = (i === this.selected ? 4 : 1.5) / s;
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(x + Math.cos(angle) * ROBOT_RADIUS * 1.5, y + Math.sin(angle) * ROBOT_RADIUS * 1.5);
      ctx.lineWidth = 3 / s;
      ctx.strokeStyle = "#ffffff";
      ctx.stroke();
      if (fallen) {
        ctx.beginPath();
        ctx.moveTo(x - 80, y - 80); ctx.lineTo(x + 80, y + 80);
        ctx.moveTo(x - 80, y + 80); ctx.lineTo(x + 80, y - 80);
        ctx.strokeStyle = "#000000";
        ctx.stroke();
      }
      // the number, upright
      ctx.save();
      ctx.translate(x, y);
      ctx.scale(1, -1);
      ctx.fillStyle = "#ffffff";
      ctx.font = "bold 120px sans-serif";   // world mm: the number is as tall as the robot
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText(String(info.number), 0, 0);
      ctx.restore();
      ctx.globalAlpha = 1;
    });
    let bx = prev ? mix(prev.ball[0], frame.ball[0]) : frame.ball[0];
    let by = prev ? mix(prev.ball[1], frame.ball[1]) : frame.ball[1];
    if (drag?.target.kind === "ball") ({ x: bx, y: by } = drag.at);
    ctx.fillStyle = "#ff6f00";
    ctx.beginPath();
    ctx.arc(bx, by, BALL_RADIUS, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = "#000000";
    ctx.lineWidth = 1 / s;
    ctx.stroke();
    // the selected robot's ball-model hypotheses, on top: they are what the robot believes
    const parts = this.selected !== null ? frame.detail?.[String(this.selected)]?.particles : null;
    if (parts) {
      ctx.fillStyle = "rgba(255, 235, 59, 0.85)";
      for (const [x, y, w] of parts) {
        ctx.beginPath();
        ctx.arc(x, y, 12 + 60 * Math.sqrt(w), 0, 2 * Math.PI);
        ctx.fill();
      }
    }
  }
}
