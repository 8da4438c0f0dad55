// @ts-check
// The run view: the project's behavior playing in the simulation, in the bottom panel's
// Simulation tab. It owns the simulation channel and wires the field, the controls, the
// inspector, the timeline and the graph highlighting; it shows only what the newest frame says
// (every frame is a full snapshot tagged with the behavior's hash, and a frame of another hash
// than the table's is not drawn).
import { h } from "../dom.js";
import { RunChannel } from "./run-channel.js";
import { FieldView } from "./field-view.js";
import { GraphHighlight } from "./graph-highlight.js";
import { clock, renderTeam, renderTree, Watches } from "./inspector.js";
import { EditorLines } from "./editor-lines.js";
import { BreakpointsView } from "./breakpoints-view.js";
import { CoverageView } from "./coverage-view.js";
import { WhyView } from "./why-view.js";
import { RootOptionView } from "./root-option-view.js";
import { shownNodes } from "./graph-nodes.js";

/** @type {[string, string][]} */
const SPEEDS = [["0.1", "0.1\u00d7"], ["0.25", "0.25\u00d7"], ["0.5", "0.5\u00d7"], ["1", "1\u00d7"], ["2", "2\u00d7"],
  ["5", "5\u00d7"], ["10", "10\u00d7"], ["0", "max"]];
/** @type {[string, string][]} */
const OPPONENTS = [["ball_chaser", "ball chaser"], ["self", "this behavior"], ["walk_to_ball", "walk to ball"], ["stand", "standing"]];
const GAME_STATES = ["initial", "ready", "set", "playing", "finished"];
const INSPECTOR_MS = 100;   // how often the inspector is redrawn while the game runs
const RELOAD_DEBOUNCE_MS = 300;   // saves closer together than this reload once

/** @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));

/** @param {string} tag @param {string} testid @param {Record<string, any>} props @param {...any} children */
const hook = (tag, testid, props, ...children) => h(tag, { ...props, "data-testid": testid }, ...children);

/** @param {[string, string][]} items @param {Record<string, any>} props */
function select(items, props) {
  return /** @type {HTMLSelectElement} */ (h("select", props, ...items.map(([value, label]) => h("option", { value }, label))));
}

class RunView {
  /** @param {HTMLElement} panel */
  constructor(panel) {
    /** @type {any} the behavior table of the run */
    this.table = null;
    /** @type {any} the newest frame */
    this.frame = null;
    /** @type {number|null} */
    this.robot = null;
    this.showReps = false;
    this._inspected = 0;
    /** @type {string|null} the option whose decision the Why section explains */
    this.whyOption = null;
    this.agent = select([["", "agent"]], { title: "the agent of team blue (this behavior)", "data-testid": "sim-agent" });
    this.opponent = select(OPPONENTS, { title: "team red", "data-testid": "sim-opponent" });
    this.opponentAgent = select([["", "agent"]], { title: "the agent of team red (when it plays this behavior)",
      "data-testid": "sim-opponent-agent", hidden: true });
    this.opponent.addEventListener("change", () => { this.opponentAgent.hidden = this.opponent.value !== "self"; });
    this.seed = /** @type {HTMLInputElement} */ (h("input", { type: "number", value: "1", min: "0", class: "run-seed", title: "seed" }));
    this.play = hook("button", "sim-play", { title: "play / pause (the game runs at the chosen speed)", onclick: () => this.toggle() }, "Play");
    this.speed = select(SPEEDS, { title: "speed", "data-testid": "sim-speed" });
    this.speed.value = "1";
    this.speed.addEventListener("change", () => this.command("speed", { speed: Number(this.speed.value) }));
    this.time = hook("span", "sim-time", { class: "run-time", title: "simulated time" }, "0:00");
    this.score = hook("span", "sim-score", { class: "run-score" }, "0 : 0");
    this.gameState = hook("span", "sim-state", { class: "run-game-state" }, "");
    this.kickoff = select([["blue", "kick-off blue"], ["red", "kick-off red"]], { title: "the team that kicks off" });
    this.penalize = hook("button", "sim-penalize", { title: "penalise the selected robot (or bring it back)", disabled: true,
      onclick: () => this._penalize() }, "Penalise");
    this.message = h("span", { class: "run-message", role: "status" }, "");
    this.scenarioPath = /** @type {HTMLInputElement} */ (hook("input", "sim-scenario-path", { type: "text",
      placeholder: "scenarios/NAME.toml", class: "run-log-path", title: "a scenario file, relative to the project",
      "aria-label": "scenario file" }));
    this.coverageButton = hook("button", "sim-coverage", { title: "coverage of the run on the option graph, and the states never visited",
      onclick: () => this._toggleCoverage(this.coverageButton) }, "Coverage");
    this.coveragePath = /** @type {HTMLInputElement} */ (hook("input", "sim-coverage-path", { type: "text", value: "coverage.json",
      class: "run-log-path", title: "a coverage file, relative to the project", "aria-label": "coverage file" }));
    this.logPath = /** @type {HTMLInputElement} */ (hook("input", "sim-log-path", { type: "text", value: "runs/run.jsonl",
      class: "run-log-path", title: "the log file, relative to the project", "aria-label": "log file" }));
    const toolbar = h("div", { class: "run-toolbar" },
      this.agent, h("span", {}, "vs"), this.opponent, this.opponentAgent, this.seed,
      hook("button", "sim-start", { title: "a new run with these teams", onclick: () => this.start() }, "New run"),
      this.scenarioPath,
      hook("button", "sim-open-scenario", { title: "a new run set up as a scenario file says (docs/scenarios.md)",
        onclick: () => this._openScenario() }, "Open scenario"),
      h("span", { class: "run-sep" }),
      this.play,
      hook("button", "sim-step", { title: "one frame (32 ms)", onclick: () => this.command("step", { frames: 1 }) }, "Step"),
      this.speed, this.time, this.score, this.gameState,
      h("span", { class: "run-sep" }),
      ...GAME_STATES.map((s) => hook("button", `sim-gc-${s}`, { class: "gc", title: `game controller: ${s}`,
        onclick: () => this.command("game_state", { state: s, kickoff: this.kickoff.value }) }, s)),
      this.kickoff, this.penalize,
      hook("button", "sim-apply", { title: "save every file and swap the behavior into the running robots (also after each save)",
        onclick: () => this._apply() }, "Apply"),
      this.coverageButton,
      this.coveragePath, hook("button", "sim-load-coverage", { title: "paint a coverage file of the project (xabsl test --coverage) on the option graph",
        onclick: () => this._loadCoverage() }, "Load coverage"),
      h("span", { class: "run-sep" }), this.logPath,
      hook("button", "sim-save-log", { title: "save the run as a simulation log (docs/sim-log.md)", onclick: () => this._saveLog() }, "Save log"),
      hook("button", "sim-open-log", { title: "replay a simulation log of the project", onclick: () => this._openLog() }, "Open log"),
      this.message);
    this.canvas = /** @type {HTMLCanvasElement} */ (hook("canvas", "sim-field", { class: "run-field" }));
    this.field = new FieldView(this.canvas, {
      onSelect: (robot) => this.selectRobot(robot),
      onDragStart: () => { if (this.frame?.playing) this.command("pause"); },
      onPlace: (target, at) => {
        const where = { x: Math.round(at.x), y: Math.round(at.y) };
        if (target.kind === "ball") this.command("place_ball", where);
        else this.command("place_robot", { robot: target.robot, ...where });
      },
    });
    this.robotTitle = h("div", { class: "run-robot-title" }, "no robot selected");
    this.tree = hook("div", "activation-tree", { class: "activation-tree" });
    this.team = hook("div", "sim-team", { class: "run-team" });
    this.watchList = h("div", { class: "watch-list" });
    this.watches = new Watches(this.watchList, {
      onChange: () => this._sendSelection(),
      onOverride: (kind, symbol, value) => {
        if (this.robot !== null) this.command("override", { robot: this.robot, kind, symbol, value });
      },
    });
    this.rootOptionRoot = hook("div", "sim-root-override", { class: "run-root-option" });
    this.rootOption = new RootOptionView(this.rootOptionRoot, {
      onRun: (option, parameters, team) => {
        if (this.robot !== null) this.command("root_option", { robot: this.robot, option, parameters, team });
      },
      onRemove: (team) => { if (this.robot !== null) this.command("root_option", { robot: this.robot, option: null, team }); },
    });
    this.watchInput = /** @type {HTMLInputElement} */ (h("input", { type: "text", list: "run-symbols", class: "watch-add",
      placeholder: "watch a symbol", "aria-label": "watch a symbol", "data-testid": "sim-watch-add" }));
    this.watchInput.addEventListener("keydown", (e) => { if (e.key === "Enter") this._addWatch(); });
    this.symbols = h("datalist", { id: "run-symbols" });
    this.solutions = h("div", { class: "run-solutions" });
    this.reps = h("pre", { class: "run-reps" });
    const repsBox = h("details", { class: "run-reps-box" }, h("summary", {}, "Representations"), this.reps);
    repsBox.addEventListener("toggle", () => { this.showReps = /** @type {HTMLDetailsElement} */ (repsBox).open; this._sendSelection(); });
    this.particles = /** @type {HTMLInputElement} */ (hook("input", "sim-particles", { type: "checkbox" }));
    this.particles.addEventListener("change", () => this._sendSelection());
    this.follow = /** @type {HTMLInputElement} */ (h("input", { type: "checkbox" }));
    this.follow.addEventListener("change", () => { this.highlight.follow = this.follow.checked; });
    this.bpRoot = h("div", { class: "run-breakpoints" });
    this.whyRoot = hook("div", "sim-why", { class: "run-why" });
    this.coverageList = hook("div", "sim-never", { class: "run-coverage-list" });
    const inspector = h("div", { class: "run-inspector" },
      h("div", { class: "run-inspector-head" }, this.robotTitle,
        h("label", { title: "the ball model's particles of the selected robot, when it keeps any" }, this.particles, " particles"),
        h("label", { title: "graphs scroll to the active node" }, this.follow, " follow")),
      this.tree, h("div", { class: "pane-title" }, "Why"), this.whyRoot,
      h("div", { class: "pane-title" }, "Team"), this.team,
      h("div", { class: "pane-title" }, "Root option"), this.rootOptionRoot,
      h("div", { class: "pane-title" }, "Watches"), h("div", { class: "watch-bar" }, this.watchInput, this.symbols), this.watchList,
      h("div", { class: "pane-title" }, "Breakpoints"), this.bpRoot, this.coverageList,
      h("div", { class: "pane-title" }, "Solutions"), this.solutions, repsBox);
    // The engines time their options only while the inspector is on screen (the bottom panel
    // may show another tab): profiling follows its visibility.
    this._inspectorShown = false;
    new IntersectionObserver((entries) => {
      const shown = entries[entries.length - 1].isIntersecting;
      if (shown === this._inspectorShown) return;
      this._inspectorShown = shown;
      this._sendSelection();
    }).observe(inspector);
    this.timeline = /** @type {HTMLInputElement} */ (hook("input", "sim-timeline", { type: "range", min: "0", max: "0", value: "0",
      class: "run-timeline-range", "aria-label": "timeline" }));
    this.timeline.addEventListener("input", () => this._seek());
    this.frameLabel = h("span", { class: "run-frame-label" }, "");
    panel.replaceChildren(h("div", { class: "run-view" }, toolbar,
      h("div", { class: "run-body" }, this.canvas, inspector),
      h("div", { class: "run-timeline" }, this.timeline, this.frameLabel)));
    this.highlight = new GraphHighlight($("option-graph"), $("call-graph"), shownNodes);
    this.editorLines = new EditorLines($("editor"));
    this.whyView = new WhyView(this.whyRoot, $("decision-graph"));
    this.breakpoints = new BreakpointsView(this.bpRoot, $("option-graph"), {
      shownOption: () => this.highlight.shownOption(),
      nodes: shownNodes,
      onChange: (items) => this._sendBreakpoints(items),
    });
    this.coverage = new CoverageView(this.coverageList, $("option-graph"), {
      shownOption: () => this.highlight.shownOption(),
      report: () => this.command("coverage", { team: this._teamTable()?.team ?? "blue" }),
      reveal: (option, state) => this.reveal(option, state),
      nodes: shownNodes,
    });
    this.channel = new RunChannel({
      onOpen: () => this.start(),
      onClose: () => this._status("disconnected"),
      onMessage: (m) => this._onMessage(m),
    });
    /** @type {number|undefined} */
    this._reloadTimer = undefined;
    // Saving reloads the behavior into the running robots (several saves in a row: once).
    window.addEventListener("xabsl:saved", () => this._scheduleReload());
    // the browser tests, the benchmark and scripts/screenshots read the view (frame, table, counters)
    /** @type {any} */ (window).xabslRun = this;
  }

  // -- commands ---------------------------------------------------------------------------------
  /** @param {string} type @param {object} [fields] */
  async command(type, fields = {}) {
    try {
      const result = await this.channel.request(type, fields);
      if (this.message.classList.contains("error")) this._status("");   // the last error is over
      return result;
    } catch (error) {
      const e = /** @type {any} */ (error);
      this._status(`${type}: ${e.message}`, e.diagnostics, true);
      return null;
    }
  }

  async start() {
    const self = this.opponent.value === "self";
    const result = await this.command("start", { agent: this.agent.value || null, opponent: this.opponent.value,
      opponent_agent: self ? this.opponentAgent.value || null : null, seed: Number(this.seed.value) || 0 });
    if (result) await this._afterStart(result);
  }

  /** The controls and the run's settings after a new run began. @param {{agents: string[]}} result */
  async _afterStart(result) {
    for (const choice of [this.agent, this.opponentAgent]) {
      const chosen = choice.value;
      choice.replaceChildren(...result.agents.map((/** @type {string} */ a) => h("option", { value: a }, a)));
      choice.value = chosen && result.agents.includes(chosen) ? chosen : result.agents[0] ?? "";
    }
    await this.command("speed", { speed: Number(this.speed.value) });
    this._sendSelection();
    await this._sendBreakpoints(this.breakpoints.items);
    this.coverage.refresh();
  }

  /** @param {import("./breakpoints-view.js").Breakpoint[]} items */
  async _sendBreakpoints(items) {
    if (!this.table || this.table.log) return;
    const result = await this.command("breakpoints", { items });
    if (result) this.breakpoints.setStatus(result.breakpoints);
  }

  _apply() {
    window.dispatchEvent(new CustomEvent("xabsl:save-all"));
    this._scheduleReload();
  }

  _scheduleReload() {
    if (!this.table || this.table.log) return;
    clearTimeout(this._reloadTimer);
    this._reloadTimer = window.setTimeout(() => this._reload(), RELOAD_DEBOUNCE_MS);
  }

  async _reload() {
    try {
      const result = await this.channel.request("reload");
      this.breakpoints.setStatus(result.breakpoints);
      this._status([`reloaded the behavior at frame ${result.frame}`, ...result.notices].join("; "));
    } catch (error) {
      const e = /** @type {any} */ (error);
      this._status(e.status === 422 ? "not reloaded: the behavior has errors (see Problems); the running one goes on"
        : `reload: ${e.message}`, e.diagnostics, true);
    }
  }

  /** @param {HTMLElement} button */
  _toggleCoverage(button) {
    const on = !this.coverage.on;
    button.classList.toggle("active", on);
    this.coverage.toggle(on);
  }

  async _loadCoverage() {
    const report = await this.command("coverage_file", { path: this.coveragePath.value.trim(), team: this._teamTable()?.team ?? "blue" });
    if (!report) return;
    this.coverageButton.classList.add("active");
    this.coverage.show(report);
  }

  /** A click on an option of the tree: explain its decision, and show where it is written. @param {string} option @param {string|null} state */
  explain(option, state) {
    if (this.whyOption !== option) {
      this.whyOption = option;
      this._sendSelection();
    }
    this.reveal(option, state);
  }

  /** Show where `option` (and its `state`) is written, in the editor. @param {string} option @param {string|null} state */
  reveal(option, state) {
    const source = this._teamTable()?.sources?.[option];
    if (!source) return;
    const line = state !== null ? source.states[state] ?? source.line : source.line;
    window.dispatchEvent(new CustomEvent("xabsl:reveal", { detail: { path: source.path, line, col: 1 } }));
  }

  toggle() {
    this.command(this.frame?.playing ? "pause" : "play");
  }

  /** @param {number|null} robot */
  selectRobot(robot) {
    this.robot = robot;
    this.field.selected = robot;
    this.watches.clear();
    this._sendSelection();
    this._renderInspector();
  }

  _sendSelection() {
    if (!this.channel.isOpen || !this.table) return;
    this.command("select", { robots: this.robot === null ? [] : [this.robot], inputs: this.watches.inputs(),
      outputs: this.watches.outputs(), reps: this.showReps, why: this.whyOption,
      particles: this.particles.checked, profile: this.robot !== null && this._inspectorShown });
  }

  _addWatch() {
    const text = this.watchInput.value.trim();
    const team = this._teamTable();
    if (!team || !text) return;
    const kind = team.inputs.includes(text) ? "input" : team.outputs.includes(text) ? "output" : null;
    if (!kind) { this._status(`no input or output symbol ${text} in this behavior`, undefined, true); return; }
    this.watches.add(kind, text);
    this.watchInput.value = "";
  }

  _penalize() {
    if (this.robot === null || !this.frame) return;
    const penalized = !!(this.frame.robots[this.robot][4] & 1);
    this.command("penalize", { robot: this.robot, penalized: !penalized });
  }

  async _openScenario() {
    const path = this.scenarioPath.value.trim();
    const result = await this.command("open_scenario", { path });
    if (!result) return;
    await this._afterStart(result);
    this._status(`scenario: ${result.scenario}`);
  }

  async _saveLog() {
    const result = await this.command("save_log", { path: this.logPath.value.trim() });
    if (result) this._status(`saved ${result.frames} frames to ${result.path}`);
  }

  async _openLog() {
    const result = await this.command("load_log", { path: this.logPath.value.trim() });
    if (result) this._status(`replaying ${this.logPath.value.trim()} (${result.frames} frames)`);
  }

  _seek() {
    this.command("seek", { frame: Number(this.timeline.value) });
  }

  /** A message in the toolbar; `error` marks it as one (the next command that works clears it).
   * @param {string} text @param {string} [diagnostics] @param {boolean} [error] */
  _status(text, diagnostics, error = !!diagnostics) {
    this.message.textContent = text;
    this.message.title = diagnostics ?? "";
    this.message.classList.toggle("error", error);
  }

  // -- messages ---------------------------------------------------------------------------------
  /** @param {any} message */
  _onMessage(message) {
    if (message.type === "run") {
      this.table = message;
      this.field.setTable(message);
      const blue = message.teams.find((/** @type {any} */ t) => t.options.length);
      if (blue) this.breakpoints.setTable(blue);
      this.frame = null;
      this.watches.clear();
      if (this.robot !== null && this.robot >= message.robots.length) this.selectRobot(null);
      this.symbols.replaceChildren(...message.teams.flatMap((/** @type {any} */ t) => [...t.inputs, ...t.outputs])
        .filter((/** @type {string} */ s, /** @type {number} */ i, /** @type {string[]} */ all) => all.indexOf(s) === i)
        .map((/** @type {string} */ s) => h("option", { value: s })));
    } else if (message.type === "frame") {
      if (!this.table || message.hash !== this.table.hash) return;   // a frame of another behavior
      this.frame = message;
      this.field.setFrame(message, message.playing);
      this._renderFrame();
    } else if (message.type === "paused") {
      if (message.reason === "error") this._status(`the simulation stopped: ${message.error}`, undefined, true);
      if (message.reason === "breakpoint") this._onBreakpoint(message);
    } else if (message.type === "error") {
      this._status(message.error, undefined, true);
    }
  }

  /** A breakpoint paused the game: select the robot, mark the breakpoint, show the source. @param {any} hit */
  _onBreakpoint(hit) {
    this.breakpoints.markHit(hit.breakpoint);
    this.selectRobot(hit.robot);
    const robot = `${this.table.robots[hit.robot].team} ${this.table.robots[hit.robot].number}`;
    this._status(`breakpoint: ${robot}, ${hit.condition ? `${hit.condition} became true` : `${hit.option} ${hit.state}`}`);
    if (hit.source) window.dispatchEvent(new CustomEvent("xabsl:reveal", { detail: { ...hit.source } }));
  }

  _teamTable() {
    if (!this.table) return null;
    const robot = this.robot ?? 0;
    return this.table.teams.find((/** @type {any} */ t) => t.team === this.table.robots[robot].team);
  }

  _renderFrame() {
    const f = this.frame;
    this.time.textContent = clock(f.t_ms);
    this.score.textContent = `${f.game.score[0]} : ${f.game.score[1]}`;
    this.gameState.textContent = `${f.game.state}${f.game.state === "playing" ? "" : ` (kick-off ${f.game.kickoff})`}, half ${f.game.half}`;
    this.play.textContent = f.playing ? "Pause" : "Play";
    this.play.classList.toggle("active", f.playing);
    this.timeline.min = String(f.first);
    this.timeline.max = String(f.last);
    if (document.activeElement !== this.timeline) this.timeline.value = String(f.frame);
    this.frameLabel.textContent = `frame ${f.frame} of ${f.last}`;
    const detail = this.robot === null ? undefined : f.detail?.[String(this.robot)];
    this.watches.record(f.frame, detail?.watch);
    // While the game runs, the inspector follows at INSPECTOR_MS; the field draws every frame.
    const now = performance.now();
    if (!f.playing || now - this._inspected >= INSPECTOR_MS) {
      this._inspected = now;
      this._renderInspector();
    }
  }

  _renderInspector() {
    const f = this.frame, table = this.table, robot = this.robot;
    this.penalize.toggleAttribute("disabled", robot === null);
    if (!f || !table || robot === null) {
      this.robotTitle.textContent = "no robot selected";
      renderTree(this.tree, undefined, { onOption: () => {} });
      this.team.replaceChildren();
      this.highlight.set([]);
      return;
    }
    const info = table.robots[robot];
    const penalized = f.robots[robot][4] & 1;
    this.robotTitle.textContent = `${info.team} ${info.number}${penalized ? " (penalised)" : ""}`;
    this.penalize.textContent = penalized ? "Unpenalise" : "Penalise";
    const detail = f.detail?.[String(robot)];
    renderTree(this.tree, detail?.tree, { onOption: (option, state) => this.explain(option, state) }, detail?.tree_us);
    this.rootOption.setTeam(this._teamTable());
    this.rootOption.update(detail?.overrides?.root);
    renderTeam(this.team, table, f, robot, (r) => this.selectRobot(r));
    this.watches.update(detail?.watch, detail?.overrides);
    this._renderSolutions(detail?.solutions);
    this.reps.textContent = detail?.representations ? JSON.stringify(detail.representations, null, 1) : "";
    const team = this._teamTable();
    const path = f.active[robot] ?? [];
    /** @type {[string, string][]} */
    const named = [];
    for (let i = 0; i + 1 < path.length; i += 2) named.push([team.options[path[i]], team.states[path[i]][path[i + 1]]]);
    this.highlight.set(named);
    this.whyView.show(this.whyOption, detail?.why ?? null);
    this.editorLines.set(named, team.sources ?? {}, detail?.why ?? null);
  }

  /** @param {Record<string, string>|undefined} active */
  _renderSolutions(active) {
    if (!active || !this.table) { this.solutions.replaceChildren(); return; }
    const key = JSON.stringify(active);
    if (this.solutions.dataset.key === key) return;
    this.solutions.dataset.key = key;
    this.solutions.replaceChildren(...Object.entries(this.table.modules)
      .filter(([, names]) => /** @type {string[]} */ (names).length > 1)
      .map(([module, names]) => {
        const choice = select(/** @type {string[]} */ (names).map((n) => [n, n]), { "aria-label": module, dataset: { module } });
        choice.value = active[module];
        choice.addEventListener("change", () => this.command("solution", { robot: this.robot, module, solution: choice.value }));
        return h("label", { class: "solution" }, h("span", {}, module), choice);
      }));
  }
}

const panel = document.getElementById("panel-simulation");
if (panel) new RunView(panel);
