// @ts-check
// The run view finds the nodes of the IDE's graphs through the node map the server sends with every
// graph (node id -> kind, name, span, decision record: editor/server/graph_nodes.py), kept in the
// IDE's store; it never spells node ids or takes them apart.

/** @typedef {Record<string, import("../state.js").GraphNodeJson>} NodeMap */

/** The node map of the graphs the IDE shows. @returns {NodeMap} */
export function shownNodes() {
  return /** @type {any} */ (window).xabslIde?.store.getState().graph.nodeMap ?? {};
}

/**
 * The ids of the nodes of one kind, by name.
 * @param {NodeMap} nodes @param {import("../state.js").GraphNodeJson["kind"]} kind @returns {Map<string, string>}
 */
export function idsByName(nodes, kind) {
  const ids = new Map();
  for (const [id, node] of Object.entries(nodes)) if (node.kind === kind) ids.set(node.name, id);
  return ids;
}
