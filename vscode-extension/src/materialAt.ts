// The material whose definition holds a position, from the server's
// document symbols (materials have the detail "material", docs/server.md).
// Kept free of the `vscode` module so that it runs under `node --test`.

export interface Position {
  line: number;
  character: number;
}

export interface SymbolLike {
  name: string;
  detail?: string;
  range: { start: Position; end: Position };
  children?: SymbolLike[];
}

function before(a: Position, b: Position): boolean {
  return a.line < b.line || (a.line === b.line && a.character <= b.character);
}

function contains(symbol: SymbolLike, position: Position): boolean {
  return before(symbol.range.start, position) && before(position, symbol.range.end);
}

/** The material at `position`; else the only material of the document. */
export function materialAt(symbols: SymbolLike[], position: Position): string | undefined {
  const materials = symbols.filter((symbol) => symbol.detail === "material");
  const around = materials.find((symbol) => contains(symbol, position));
  if (around) {
    return around.name;
  }
  return materials.length === 1 ? materials[0].name : undefined;
}
