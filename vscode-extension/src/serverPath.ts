// Where the language server's binary is: the `mdl.server.path` setting,
// else the binary bundled in the extension, else `mdl-lsp` on PATH. Kept
// free of the `vscode` module so that it runs under `node --test`.
import * as fs from "node:fs";
import * as path from "node:path";

export type ServerSource = "setting" | "bundled" | "PATH";

export type Resolution =
  | { ok: true; path: string; source: ServerSource }
  | { ok: false; message: string };

export interface Places {
  /** The `mdl.server.path` setting, as the user wrote it. */
  configured: string | null | undefined;
  /** The binary inside the extension, which may be absent. */
  bundled: string;
  /** The PATH variable the server would be started with. */
  pathVariable: string | undefined;
  /** The binary's file name on this platform. */
  binaryName: string;
  /** Expands `~` and `${userHome}` in the setting. */
  home: string;
  isExecutable?: (file: string) => boolean;
}

export function isExecutableFile(file: string): boolean {
  try {
    if (!fs.statSync(file).isFile()) {
      return false;
    }
    if (process.platform === "win32") {
      return true;
    }
    fs.accessSync(file, fs.constants.X_OK);
    return true;
  } catch {
    return false;
  }
}

export function expandHome(value: string, home: string): string {
  if (value === "~" || value.startsWith("~/")) {
    return path.join(home, value.slice(1));
  }
  return value.replace("${userHome}", home);
}

export function resolveServer(places: Places): Resolution {
  const isExecutable = places.isExecutable ?? isExecutableFile;
  const configured = places.configured?.trim();
  if (configured) {
    const file = expandHome(configured, places.home);
    // A path the user chose is never silently replaced by another binary.
    if (isExecutable(file)) {
      return { ok: true, path: file, source: "setting" };
    }
    return {
      ok: false,
      message: `The setting mdl.server.path is ${JSON.stringify(configured)}, which is not an executable file.`,
    };
  }
  if (isExecutable(places.bundled)) {
    return { ok: true, path: places.bundled, source: "bundled" };
  }
  for (const folder of (places.pathVariable ?? "").split(path.delimiter)) {
    if (!folder) {
      continue;
    }
    const candidate = path.join(folder, places.binaryName);
    if (isExecutable(candidate)) {
      return { ok: true, path: candidate, source: "PATH" };
    }
  }
  return {
    ok: false,
    message:
      `No ${places.binaryName} found: this extension has no bundled server and none is on PATH. ` +
      "Set mdl.server.path to the mdl-lsp binary (built with `cargo build --release -p mdl-lsp`).",
  };
}
