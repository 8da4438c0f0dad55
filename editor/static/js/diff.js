// @ts-check
// A line diff (longest common subsequence) for the "changed on disk" bar: what is on disk
// against what is in the editor. Quadratic, so it refuses very large files.

/** @typedef {{op: " " | "-" | "+", text: string}} DiffLine */

export const DIFF_LIMIT = 4_000_000; // lines(a) * lines(b) above which no diff is computed

/**
 * @param {string} before @param {string} after
 * @returns {DiffLine[] | null}  null when the files are too large
 */
export function lineDiff(before, after) {
  const a = before.split("\n"), b = after.split("\n");
  // Common prefix and suffix first: most external edits touch a few lines.
  let start = 0;
  while (start < a.length && start < b.length && a[start] === b[start]) start++;
  let endA = a.length, endB = b.length;
  while (endA > start && endB > start && a[endA - 1] === b[endB - 1]) { endA--; endB--; }
  const n = endA - start, m = endB - start;
  if (n * m > DIFF_LIMIT) return null;
  // lcs[i][j]: LCS length of a[start+i..endA) and b[start+j..endB)
  const lcs = Array.from({ length: n + 1 }, () => new Uint32Array(m + 1));
  for (let i = n - 1; i >= 0; i--) {
    for (let j = m - 1; j >= 0; j--) {
      lcs[i][j] = a[start + i] === b[start + j] ? lcs[i + 1][j + 1] + 1 : Math.max(lcs[i + 1][j], lcs[i][j + 1]);
    }
  }
  /** @type {DiffLine[]} */
  const out = a.slice(0, start).map((text) => ({ op: /** @type {" "} */ (" "), text }));
  let i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[start + i] === b[start + j]) { out.push({ op: " ", text: a[start + i] }); i++; j++; }
    // removed lines before added ones, as diff tools print a change
    else if (i < n && (j === m || lcs[i + 1][j] >= lcs[i][j + 1])) { out.push({ op: "-", text: a[start + i] }); i++; }
    else { out.push({ op: "+", text: b[start + j] }); j++; }
  }
  for (const text of a.slice(endA)) out.push({ op: " ", text });
  return out;
}

/**
 * Only the changed lines with `context` unchanged lines around them ("..." between hunks).
 * @param {DiffLine[]} lines @param {number} [context]
 * @returns {(DiffLine | null)[]}  null marks skipped lines
 */
export function hunks(lines, context = 3) {
  const keep = new Uint8Array(lines.length);
  lines.forEach((line, index) => {
    if (line.op === " ") return;
    for (let k = Math.max(0, index - context); k <= Math.min(lines.length - 1, index + context); k++) keep[k] = 1;
  });
  /** @type {(DiffLine | null)[]} */
  const out = [];
  lines.forEach((line, index) => {
    if (keep[index]) out.push(line);
    else if (out.length === 0 || out[out.length - 1] !== null) out.push(null);
  });
  return out;
}
