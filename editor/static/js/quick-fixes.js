// @ts-check
// Quick fixes of a diagnostic, read from what the checker says: every "did you mean `x`?" hint
// offers to write `x` instead, and a `goto` to a state the option does not have offers to create
// it. The squiggle's tooltip (lint.js) and the Problems list offer the same fixes.

/**
 * @typedef {{label: string, kind: "replace", text: string} | {label: string, kind: "create-state", name: string}} QuickFix
 */

const MISSING_STATE = /^option `[^`]+` has no state `([^`]+)`$/;

/**
 * @param {import("./state.js").DiagnosticJson} diag
 * @returns {QuickFix[]}
 */
export function quickFixes(diag) {
  /** @type {QuickFix[]} */
  const fixes = [];
  if (!diag.span) return fixes;
  for (const hint of diag.hints ?? []) {
    if (!hint.startsWith("did you mean ")) continue;
    for (const match of hint.matchAll(/`([^`]+)`/g)) fixes.push({ label: `Change to ${match[1]}`, kind: "replace", text: match[1] });
  }
  const missing = MISSING_STATE.exec(diag.message);
  if (missing) fixes.push({ label: `Create state ${missing[1]}`, kind: "create-state", name: missing[1] });
  return fixes;
}
