// End-to-end test of the VS Code extension: code-server (VS Code 1.139 in a
// browser) with the built .vsix installed, driven through Chromium by
// playwright-core as a user's keys and mouse would. Run by
// tests/editors/vscode.sh, which starts code-server on MDL_E2E_URL with a
// copy of tests/editors/workspace; run with Node 24 (type stripping).
import { execFileSync } from "node:child_process";
import * as fs from "node:fs";
import * as path from "node:path";
import { chromium, type Locator, type Page } from "playwright-core";

const url = required("MDL_E2E_URL");
const workspace = required("MDL_E2E_WORKSPACE");
const artifacts = required("MDL_E2E_ARTIFACTS");
const timeout = 60_000;

function required(name: string): string {
  const value = process.env[name];
  if (!value) {
    throw new Error(`${name} is not set: run tests/editors/vscode.sh`);
  }
  return value;
}

let steps = 0;

/** Reports a step that passed, with a screenshot of what the window shows. */
async function step(page: Page, name: string): Promise<void> {
  steps += 1;
  fs.mkdirSync(artifacts, { recursive: true });
  const shot = path.join(artifacts, `vscode-${String(steps).padStart(2, "0")}.png`);
  await page.screenshot({ path: shot });
  process.stdout.write(`ok - ${name} (${path.relative(process.cwd(), shot)})\n`);
}

/** The text of the active editor's visible lines. */
async function editorText(page: Page): Promise<string> {
  const lines = page.locator(".editor-group-container.active .monaco-editor .view-lines").first();
  return (await lines.innerText()).replace(/\u00a0/g, " ");
}

async function waitForEditorText(page: Page, what: string, test: (text: string) => boolean): Promise<string> {
  const started = Date.now();
  let text = "";
  while (Date.now() - started < timeout) {
    text = await editorText(page);
    if (test(text)) {
      return text;
    }
    await page.waitForTimeout(200);
  }
  throw new Error(`timed out waiting for ${what}; the editor shows:\n${text}`);
}

/**
 * Chooses the row of the quick input (the command palette, Quick Open)
 * that shows `label`, once the list has caught up with the typed filter
 * and focuses it, and waits for the quick input to close.
 */
async function choose(page: Page, label: string): Promise<void> {
  const focused = page.locator(".quick-input-list .monaco-list-row.focused", { hasText: label }).first();
  await focused.waitFor({ state: "visible", timeout });
  await page.keyboard.press("Enter");
  await page.locator(".quick-input-widget").waitFor({ state: "hidden", timeout });
}

/**
 * Runs a command of the command palette by its title: the row whose label
 * is the title, which need not be the first (the palette's fuzzy match
 * may rank a longer title that holds the same words above it).
 */
async function runCommand(page: Page, title: string): Promise<void> {
  await page.keyboard.press("F1");
  const input = page.locator(".quick-input-widget input");
  await input.waitFor({ state: "visible", timeout });
  await input.fill(`>${title}`);
  const row = page.locator(".quick-input-list .monaco-list-row .label-name").filter({ hasText: title });
  await row.first().waitFor({ state: "visible", timeout });
  const started = Date.now();
  while (Date.now() - started < timeout) {
    const focused = page.locator(".quick-input-list .monaco-list-row.focused .label-name");
    const label = (await focused.first().innerText({ timeout: 1000 }).catch(() => "")).replace(/\s+/g, " ").trim();
    if (label === title || label.startsWith(`${title} `)) {
      await page.keyboard.press("Enter");
      await page.locator(".quick-input-widget").waitFor({ state: "hidden", timeout });
      return;
    }
    await page.keyboard.press("ArrowDown");
    await page.waitForTimeout(100);
  }
  throw new Error(`the command palette has no row "${title}"`);
}

async function openFile(page: Page, name: string): Promise<void> {
  await page.keyboard.press("Control+P");
  const input = page.locator(".quick-input-widget input");
  await input.waitFor({ state: "visible", timeout });
  await input.fill(name);
  await choose(page, name);
  await page.locator(".tab.active", { hasText: name }).waitFor({ timeout });
}

async function goTo(page: Page, line: number, column: number): Promise<void> {
  await page.keyboard.press("Control+G");
  const input = page.locator(".quick-input-widget input");
  await input.waitFor({ state: "visible", timeout });
  await input.fill(`:${line}:${column}`);
  await page.locator(".quick-input-list .monaco-list-row.focused", { hasText: `line ${line}` }).first()
    .waitFor({ state: "visible", timeout });
  await page.keyboard.press("Enter");
  await page.locator(".statusbar-item", { hasText: `Ln ${line}, Col ${column}` }).waitFor({ timeout });
}

/** The colour of the first token spelled `text` on the visible lines. */
async function colourOf(page: Page, text: string): Promise<string> {
  const spelled = new RegExp(`^${text.replace(/[.*+?^${}()|[\]\\]/g, "\\$&")}$`);
  const started = Date.now();
  // The editor renders its lines again as decorations arrive (colour
  // swatches, inlay hints), which detaches the span found before.
  while (Date.now() - started < timeout) {
    const token = page
      .locator(".editor-group-container.active .view-lines span span")
      .filter({ hasText: spelled })
      .first();
    const colour = await token
      .evaluate((element) => (element.isConnected ? getComputedStyle(element).color : ""), undefined, { timeout: 1000 })
      .catch(() => "");
    if (colour) {
      return colour;
    }
    await page.waitForTimeout(200);
  }
  throw new Error(`no token ${JSON.stringify(text)} on the visible lines`);
}

function previewRunning(module: string): boolean {
  try {
    execFileSync("pgrep", ["-f", `mdl-preview window --live --mdl ${module}`]);
    return true;
  } catch {
    return false;
  }
}

/** The text of `locator` once it holds every one of `needles`. */
async function textWith(locator: Locator, what: string, ...needles: string[]): Promise<string> {
  await locator.waitFor({ state: "visible", timeout });
  const started = Date.now();
  let text = "";
  while (Date.now() - started < timeout) {
    // Wrapped lines (the Output view wraps) are joined again.
    text = (await locator.innerText().catch(() => "")).replace(/\s+/g, " ");
    if (needles.every((needle) => text.includes(needle))) {
      return text;
    }
    await locator.page().waitForTimeout(200);
  }
  throw new Error(`timed out waiting for ${what}; it shows:\n${text}`);
}

async function main(page: Page): Promise<void> {
  await page.goto(`${url}/?folder=${encodeURIComponent(workspace)}`);
  await page.locator(".monaco-workbench").waitFor({ timeout });
  await openFile(page, "main.mdl");

  // The TextMate grammar colours the module (Default Dark Modern).
  await waitForEditorText(page, "main.mdl", (text) => text.includes("export material plastic"));
  const colours = {
    export: await colourOf(page, "export"),
    version: await colourOf(page, "1.4"),
    import: await colourOf(page, "import"),
    float: await colourOf(page, "0.8"),
  };
  const expected = {
    export: "rgb(86, 156, 214)",
    version: "rgb(181, 206, 168)",
    import: "rgb(197, 134, 192)",
    float: "rgb(181, 206, 168)",
  };
  if (JSON.stringify(colours) !== JSON.stringify(expected)) {
    throw new Error(`TextMate colours ${JSON.stringify(colours)}, expected ${JSON.stringify(expected)}`);
  }
  await step(page, "the TextMate grammar colours keywords, numbers and imports");

  // The status bar item shows the server running.
  const running = page.locator('.statusbar-item[aria-label="MDL language server: running"]');
  await running.waitFor({ timeout });
  await step(page, "the status bar item shows the server running");

  // How long the extension took to activate, as VS Code measured it.
  await runCommand(page, "Developer: Show Running Extensions");
  const row = page.locator(".runtime-extensions-editor .monaco-list-row", { hasText: "MDL: NVIDIA Material Definition Language" });
  const activation = await textWith(row.first(), "the extension's activation time", "ms");
  const milliseconds = Number(/(\d+)\s*ms/.exec(activation)?.[1]);
  await step(page, `VS Code measured the extension's activation: ${milliseconds} ms`);
  await page.keyboard.press("Control+W");

  // The Problems panel lists the module's error.
  await runCommand(page, "View: Focus Problems");
  await textWith(page.locator(".markers-panel"), "the Problems panel", "cannot find name `lerp`");
  await step(page, "the Problems panel lists the unknown name `lerp`");

  // Hover over the call of `tint`.
  await openFile(page, "main.mdl");
  await goTo(page, 9, 60);
  await runCommand(page, "Show or Focus Hover");
  await textWith(page.locator(".monaco-hover", { hasText: "color tint(color c)" }).first(), "the hover",
    "color tint(color c)", "A warmer shade of a colour");
  await step(page, "hover shows the signature and description of tint");
  await page.keyboard.press("Escape");

  // Completion after `df::` while typing.
  await goTo(page, 12, 1);
  await page.keyboard.type("export material other() = df::", { delay: 20 });
  await page.locator(".suggest-widget .monaco-list-row").first().waitFor({ state: "visible", timeout });
  // The list is long and only its visible rows are in the page: narrow it.
  await page.keyboard.type("diffuse_r", { delay: 20 });
  const suggestion = page.locator(".suggest-widget .monaco-list-row", { hasText: "diffuse_reflection_bsdf" });
  await suggestion.first().waitFor({ state: "visible", timeout });
  await step(page, "completion after df:: lists diffuse_reflection_bsdf");
  await page.keyboard.press("Escape");
  // The typed line was the empty last one: empty it again.
  await page.keyboard.press("End");
  await page.keyboard.press("Shift+Home");
  await page.keyboard.press("Shift+Home");
  await page.keyboard.press("Backspace");
  await waitForEditorText(page, "the typed line to go", (text) => !text.includes("material other"));

  // The quick fix imports ::math::lerp, and the error goes.
  // The diagnostics of the typed line may still be the editor's when the
  // menu first opens, with no fix for `lerp` yet: it is opened again.
  await goTo(page, 9, 56);
  const fix = page.locator(".action-widget .monaco-list-row", { hasText: "using ::math import lerp;" }).first();
  for (let attempt = 1; ; attempt++) {
    await runCommand(page, "Quick Fix...");
    const shown = await fix.waitFor({ state: "visible", timeout: 10_000 }).then(() => true, () => false);
    if (shown) {
      break;
    }
    if (attempt === 3) {
      throw new Error("the quick fix for `lerp` is not offered");
    }
    await page.keyboard.press("Escape");
  }
  await fix.click();
  await waitForEditorText(page, "the quick fix", (text) => text.includes("using ::math import lerp;"));
  await page.locator('.statusbar-item[aria-label="No Problems"]').waitFor({ timeout });
  await step(page, "the quick fix adds `using ::math import lerp;` and the Problems panel empties");

  // Rename `tint` across both modules.
  await goTo(page, 10, 60);
  await page.keyboard.press("F2");
  const renameBox = page.locator(".rename-box input");
  await renameBox.waitFor({ state: "visible", timeout });
  await renameBox.fill("shade");
  await page.keyboard.press("Enter");
  await waitForEditorText(page, "the rename in main.mdl", // Inlay hints (`c:`) sit inside the call in the rendered text.
    (text) => text.includes("shade(") && !text.includes("tint(") && text.includes("import shade;"));
  await openFile(page, "lib.mdl");
  await waitForEditorText(page, "the rename in lib.mdl", (text) => text.includes("export color shade(color c)"));
  await step(page, "rename reaches the declaration in lib.mdl and the using declaration");

  // The preview command starts the preview window for the saved module.
  await runCommand(page, "File: Save All");
  await openFile(page, "main.mdl");
  await goTo(page, 8, 5);
  await runCommand(page, "MDL: Preview Material at Cursor");
  const module = path.join(workspace, "scene", "main.mdl");
  const started = Date.now();
  while (!previewRunning(module)) {
    if (Date.now() - started > timeout) {
      throw new Error("the preview window did not start");
    }
    await page.waitForTimeout(250);
  }
  // A preview that cannot compile the material or open its window exits
  // at once; this one stays.
  await page.waitForTimeout(3000);
  if (!previewRunning(module)) {
    throw new Error("the preview window exited: see the server's log");
  }
  await step(page, "MDL: Preview Material at Cursor starts the preview window");

  // The live link: an unsaved new default colour reaches the window, which
  // keeps its shader and takes the new parameter values.
  const line = "export material plastic(color base = color(";
  await goTo(page, 7, line.length + 1);
  for (let i = 0; i < "0.8, 0.2, 0.1".length; i++) {
    await page.keyboard.press("Shift+ArrowRight");
  }
  await page.keyboard.type("0.1, 0.8, 0.2");
  await waitForEditorText(page, "the new colour", (text) => text.includes("color(0.1, 0.8, 0.2)"));

  // The status bar item opens the server's log, which tells of the preview
  // and of what the window did with the edit.
  await running.click();
  // (The log's view holds its last lines only: the compile errors of the
  // colour typed half-way come before.)
  await textWith(page.locator(".part.panel .monaco-editor .view-lines").first(), "the server's log",
    "the preview shows `plastic` (new parameter values, the same shader)");
  await step(page, "the status bar item opens the log: the preview took the unsaved colour without a new shader");

  // The window's render shows the unsaved colour: a screenshot (a key bound
  // to mdl.previewScreenshot in keybindings.json), whose report in the log
  // gives the mean colour of the render's centre.
  const log = page.locator(".part.panel .monaco-editor .view-lines").first();
  await page.keyboard.press("Control+Shift+Alt+1");
  const green = lastCentre(await textWith(log, "the green screenshot", "green.png after"));
  if (!(green[1] > green[0] && green[1] > green[2])) {
    throw new Error(`the render's centre is not green: ${JSON.stringify(green)}`);
  }
  await step(page, `the preview's render shows the unsaved colour (centre ${JSON.stringify(green)})`);

  // A mistake (the material's closing parenthesis deleted): the window
  // keeps its last image and says why, and the Problems panel has the
  // error; undoing it shows the material again.
  await openFile(page, "main.mdl");
  await goTo(page, 7, 1);
  await page.keyboard.press("End");
  await page.keyboard.press("Backspace");
  await waitForEditorText(page, "the broken line", (text) => text.includes("color(0.1, 0.8, 0.2)\n"));
  // (The log's view shows the end of the window's message: its error.)
  await textWith(log, "the preview's error", "expected `)` [missing-token]");
  await page.keyboard.press("Control+Shift+Alt+4");
  const kept = lastCentre(await textWith(log, "the kept screenshot", "kept.png after"));
  if (!(kept[1] > kept[0] && kept[1] > kept[2])) {
    throw new Error(`the last good image was not kept: ${JSON.stringify(kept)}`);
  }
  // The editor has the same error.
  await runCommand(page, "View: Focus Problems");
  await textWith(page.locator(".markers-panel"), "the error in the Problems panel", "expected `)`");
  await step(page, `a syntax error keeps the preview's last image (centre ${JSON.stringify(kept)}); the window and the Problems panel report it`);
  await openFile(page, "main.mdl");
  await page.keyboard.press("Control+Z");
  // Back to the server's log.
  await running.click();
  await waitForEditorText(page, "the fixed line", (text) => text.includes("color(0.1, 0.8, 0.2))"));
  await textWith(log, "the fixed material in the log", "the preview shows `plastic` (unchanged)");
  await step(page, "undoing the mistake shows the material again");

  // Write-back (mdl.preview.writeBack is on): a parameter set as the panel
  // sets it comes back as an edit of the default in the editor, and the
  // window renders the edited text.
  await page.keyboard.press("Control+Shift+Alt+2");
  await openFile(page, "main.mdl");
  await waitForEditorText(page, "the written-back colour", (text) => text.includes("color(0.1, 0.2, 0.9)"));
  await textWith(log, "the write-back in the log", "the preview wrote `base");
  await page.keyboard.press("Control+Shift+Alt+3");
  const blue = lastCentre(await textWith(log, "the blue screenshot", "blue.png after"));
  if (!(blue[2] > blue[0] && blue[2] > blue[1])) {
    throw new Error(`the render's centre is not blue: ${JSON.stringify(blue)}`);
  }
  await step(page, `a value set in the preview is written into the editor's text and rendered (centre ${JSON.stringify(blue)})`);
}

/** The colour of the last screenshot report in the log's text. */
function lastCentre(text: string): number[] {
  const reports = [...text.matchAll(/averages\s*\[([-\d.,\se]+)\]/g)];
  const last = reports.at(-1);
  if (!last) {
    throw new Error(`no screenshot report in the log:\n${text}`);
  }
  return last[1].split(",").map((number) => Number(number.trim()));
}

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"],
});
const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
let failed = false;
try {
  await main(page);
} catch (error) {
  failed = true;
  fs.mkdirSync(artifacts, { recursive: true });
  const shot = path.join(artifacts, "vscode-failure.png");
  await page.screenshot({ path: shot }).catch(() => undefined);
  process.stderr.write(`not ok - ${error instanceof Error ? error.stack ?? error.message : String(error)}\n`);
  process.stderr.write(`(a screenshot is at ${shot})\n`);
}
await browser.close();
process.exit(failed ? 1 : 0);
