import assert from "node:assert/strict";
import { test } from "node:test";
import { materialAt, type SymbolLike } from "../src/materialAt";

const range = (startLine: number, endLine: number) => ({
  start: { line: startLine, character: 0 },
  end: { line: endLine, character: 2 },
});

const symbols: SymbolLike[] = [
  { name: "tint", detail: "color tint(color c)", range: range(0, 3) },
  { name: "plastic", detail: "material", range: range(5, 12) },
  { name: "glass", detail: "material", range: range(14, 20) },
];

test("the material around the cursor", () => {
  assert.equal(materialAt(symbols, { line: 7, character: 4 }), "plastic");
  assert.equal(materialAt(symbols, { line: 20, character: 1 }), "glass");
});

test("outside every material of several: none", () => {
  assert.equal(materialAt(symbols, { line: 1, character: 0 }), undefined);
});

test("outside the only material: that one", () => {
  assert.equal(materialAt(symbols.slice(0, 2), { line: 1, character: 0 }), "plastic");
});

test("functions are not materials", () => {
  assert.equal(materialAt(symbols.slice(0, 1), { line: 1, character: 0 }), undefined);
});
