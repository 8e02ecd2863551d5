// The TextMate grammar, tokenized by the same engine as VS Code
// (vscode-textmate with the Oniguruma WebAssembly build).
import assert from "node:assert/strict";
import * as fs from "node:fs";
import * as path from "node:path";
import { before, test } from "node:test";
import * as oniguruma from "vscode-oniguruma";
import * as textmate from "vscode-textmate";

const extensionRoot = path.join(__dirname, "..", "..", "..");
const grammarPath = path.join(extensionRoot, "syntaxes", "mdl.tmLanguage.json");

let grammar: textmate.IGrammar;

before(async () => {
  const wasm = fs.readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns: string[]) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text: string) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (scopeName: string) =>
      scopeName === "source.mdl"
        ? textmate.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath)
        : null,
  });
  const loaded = await registry.loadGrammar("source.mdl");
  assert.ok(loaded, "the grammar loads");
  grammar = loaded;
});

/** Every token of `source` as [text, innermost scope, all scopes]. */
function tokens(source: string): Array<[string, string, string[]]> {
  const found: Array<[string, string, string[]]> = [];
  let stack = textmate.INITIAL;
  for (const line of source.split("\n")) {
    const result = grammar.tokenizeLine(line, stack);
    for (const token of result.tokens) {
      const text = line.slice(token.startIndex, token.endIndex);
      found.push([text, token.scopes[token.scopes.length - 1], token.scopes]);
    }
    stack = result.ruleStack;
  }
  return found;
}

/** The innermost scope of the first token spelled `text` (after `after` tokens of it). */
function scopeOf(source: string, text: string, after = 0): string {
  const matching = tokens(source).filter(([spelled]) => spelled === text);
  assert.ok(matching.length > after, `no token ${JSON.stringify(text)} in:\n${source}`);
  return matching[after][1];
}

const module = `mdl 1.4;
import ::df::*;
using ::scene::lib import tint;

/* A block
   comment */
export material plastic(
    color base = color(0.8, 0.2, 0.1) [[ anno::display_name("Base \\"colour\\"") ]],
    uniform float roughness = 0.5f
) = material(
    surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint(base)))
);

export struct layer { int count = 0x1F; };
export float halved(float x) { for (int i = 0; i < 4; ++i) { x *= 0.5; } return x; } // halves
`;

test("the version declaration", () => {
  assert.equal(scopeOf(module, "mdl"), "keyword.other.version.mdl");
  assert.equal(scopeOf(module, "1.4"), "constant.numeric.version.mdl");
});

test("imports name modules", () => {
  assert.equal(scopeOf(module, "import"), "keyword.control.import.mdl");
  assert.equal(scopeOf(module, "df"), "entity.name.namespace.mdl");
  assert.equal(scopeOf(module, "using"), "keyword.control.import.mdl");
  assert.equal(scopeOf(module, "scene"), "entity.name.namespace.mdl");
});

test("comments", () => {
  assert.equal(scopeOf(module, " A block"), "comment.block.mdl");
  assert.equal(scopeOf(module, "   comment "), "comment.block.mdl");
  assert.equal(scopeOf(module, " halves"), "comment.line.double-slash.mdl");
});

test("declarations", () => {
  assert.equal(scopeOf(module, "export"), "storage.modifier.export.mdl");
  assert.equal(scopeOf(module, "plastic"), "entity.name.function.material.mdl");
  assert.equal(scopeOf(module, "layer"), "entity.name.type.mdl");
  assert.equal(scopeOf(module, "struct"), "storage.type.struct.mdl");
  assert.equal(scopeOf(module, "halved"), "entity.name.function.mdl");
  assert.equal(scopeOf(module, "uniform"), "storage.modifier.uniform.mdl");
});

test("types, literals and calls", () => {
  assert.equal(scopeOf(module, "color"), "support.type.primitive.mdl");
  assert.equal(scopeOf(module, "material", 1), "support.type.material.mdl");
  assert.equal(scopeOf(module, "0.8"), "constant.numeric.float.mdl");
  assert.equal(scopeOf(module, "0.5f"), "constant.numeric.float.mdl");
  assert.equal(scopeOf(module, "0x1F"), "constant.numeric.hex.mdl");
  assert.equal(scopeOf(module, "4"), "constant.numeric.integer.mdl");
  assert.equal(scopeOf(module, "diffuse_reflection_bsdf"), "entity.name.function.call.mdl");
  assert.equal(scopeOf(module, "scattering"), "variable.parameter.named-argument.mdl");
  assert.equal(scopeOf(module, "for"), "keyword.control.loop.mdl");
  assert.equal(scopeOf(module, "return"), "keyword.control.flow.mdl");
});

test("annotations and strings with escapes", () => {
  assert.equal(scopeOf(module, "display_name"), "entity.name.function.decorator.mdl");
  assert.equal(scopeOf(module, "[["), "punctuation.definition.annotation.begin.mdl");
  assert.equal(scopeOf(module, '\\"'), "constant.character.escape.mdl");
  assert.equal(scopeOf(module, "Base "), "string.quoted.double.mdl");
});

test("reserved words are marked", () => {
  assert.equal(scopeOf("half h = 1.0;", "half"), "invalid.illegal.reserved.mdl");
});

test("an unterminated string ends at its line", () => {
  const scopes = tokens('string s = "open\nfloat f = 1.0;');
  const float = scopes.find(([text]) => text === "float");
  assert.equal(float?.[1], "support.type.primitive.mdl");
});
