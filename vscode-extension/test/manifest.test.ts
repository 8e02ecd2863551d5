// package.json against the files and the code: every contributed file
// exists and parses, every command the code registers or a menu names is
// declared, and every setting the code reads is declared.
import assert from "node:assert/strict";
import * as fs from "node:fs";
import * as path from "node:path";
import { test } from "node:test";

const root = path.join(__dirname, "..", "..", "..");
const manifest = JSON.parse(fs.readFileSync(path.join(root, "package.json"), "utf8"));
const sources = fs
  .readdirSync(path.join(root, "src"))
  .map((file) => fs.readFileSync(path.join(root, "src", file), "utf8"))
  .join("\n");

test("contributed files exist and are JSON", () => {
  const files = [
    ...manifest.contributes.languages.map((language: { configuration: string }) => language.configuration),
    ...manifest.contributes.grammars.map((grammar: { path: string }) => grammar.path),
    ...manifest.contributes.snippets.map((snippet: { path: string }) => snippet.path),
  ];
  for (const file of files) {
    JSON.parse(fs.readFileSync(path.join(root, file), "utf8"));
  }
});

test("commands registered and named in menus are declared", () => {
  const declared = new Set(manifest.contributes.commands.map((command: { command: string }) => command.command));
  const registered = [...sources.matchAll(/registerCommand\("([^"]+)"/g)].map((match) => match[1]);
  assert.ok(registered.length >= 4);
  for (const command of registered) {
    assert.ok(declared.has(command), `${command} is registered but not declared`);
  }
  for (const entries of Object.values(manifest.contributes.menus) as Array<Array<{ command: string }>>) {
    for (const entry of entries) {
      assert.ok(declared.has(entry.command), `${entry.command} is in a menu but not declared`);
    }
  }
});

test("settings the code reads are declared", () => {
  const declared = new Set(Object.keys(manifest.contributes.configuration.properties));
  const read = [...sources.matchAll(/\.get<.*?>\("([^"]+)"\)/g)].map((match) => `mdl.${match[1]}`);
  assert.ok(read.length >= 3);
  for (const setting of read) {
    assert.ok(declared.has(setting), `${setting} is read but not declared`);
  }
  for (const restricted of manifest.capabilities.untrustedWorkspaces.restrictedConfigurations) {
    assert.ok(declared.has(restricted), `${restricted} is restricted but not declared`);
  }
});

test("the semantic token types of the server have scopes", () => {
  // The legend of mdl-lsp (docs/server.md, semantic tokens).
  const legend = ["namespace", "type", "struct", "enum", "enumMember", "parameter", "variable",
    "property", "function", "material", "decorator"];
  const scopes = manifest.contributes.semanticTokenScopes[0].scopes;
  for (const type of legend) {
    assert.ok(scopes[type], `no scope for the token type ${type}`);
  }
});
