// Builds the vendored browser assets of the xabsl IDE into ../static/vendor/:
//   codemirror.js  one ES module bundling the CodeMirror 6 packages (src/codemirror.js)
//   viz.js         the @viz-js/viz ES module (Graphviz compiled to WASM, inlined)
// Run from this directory: `npm ci && npm run build`. The output is git-ignored.
import { build } from "esbuild";
import { copyFileSync, mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, "..", "static", "vendor");
mkdirSync(out, { recursive: true });

await build({
  entryPoints: [join(here, "src", "codemirror.js")],
  bundle: true,
  format: "esm",
  minify: true,
  target: "es2022",
  legalComments: "eof",
  outfile: join(out, "codemirror.js"),
  logLevel: "warning",
});

copyFileSync(join(here, "node_modules", "@viz-js", "viz", "dist", "viz.js"), join(out, "viz.js"));

// Type declarations beside the bundles, for `npm run check` (tsc over the // @ts-check modules):
// the bundle's API is exactly the re-exports of src/codemirror.js.
copyFileSync(join(here, "src", "codemirror.js"), join(out, "codemirror.d.ts"));
writeFileSync(join(out, "viz.d.ts"), 'export * from "@viz-js/viz";\n');
console.log(`built ${join("static", "vendor")}: codemirror.js, viz.js`);
