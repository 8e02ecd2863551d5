import assert from "node:assert/strict";
import * as path from "node:path";
import { test } from "node:test";
import { resolveServer, type Places } from "../src/serverPath";

function places(executables: string[], overrides: Partial<Places> = {}): Places {
  return {
    configured: undefined,
    bundled: "/ext/server/mdl-lsp",
    pathVariable: ["/usr/local/bin", "/usr/bin"].join(path.delimiter),
    binaryName: "mdl-lsp",
    home: "/home/user",
    isExecutable: (file) => executables.includes(file),
    ...overrides,
  };
}

test("the setting comes first, with ~ expanded", () => {
  const found = resolveServer(places(["/home/user/bin/mdl-lsp", "/ext/server/mdl-lsp"], { configured: "~/bin/mdl-lsp" }));
  assert.deepEqual(found, { ok: true, path: "/home/user/bin/mdl-lsp", source: "setting" });
});

test("a setting naming no executable is an error naming the setting, not a fallback", () => {
  const found = resolveServer(places(["/ext/server/mdl-lsp"], { configured: "/nowhere/mdl-lsp" }));
  assert.equal(found.ok, false);
  assert.match(!found.ok ? found.message : "", /mdl\.server\.path/);
});

test("without a setting, the bundled binary", () => {
  const found = resolveServer(places(["/ext/server/mdl-lsp", "/usr/bin/mdl-lsp"], { configured: "  " }));
  assert.deepEqual(found, { ok: true, path: "/ext/server/mdl-lsp", source: "bundled" });
});

test("without a bundled binary, the first on PATH", () => {
  const found = resolveServer(places(["/usr/bin/mdl-lsp"]));
  assert.deepEqual(found, { ok: true, path: "/usr/bin/mdl-lsp", source: "PATH" });
});

test("none found: a message naming the setting", () => {
  const found = resolveServer(places([]));
  assert.equal(found.ok, false);
  assert.match(!found.ok ? found.message : "", /Set mdl\.server\.path/);
});
