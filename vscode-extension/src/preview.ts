// "MDL: Preview Material at Cursor" and "MDL: Pin Preview to Material at
// Cursor": ask the server to open the material preview for the material
// around the cursor, through the server's `mdl.previewMaterial` command
// (the one the "Preview material" code lens runs, with the same
// arguments: the document's URI and the material; pinning adds
// `{"pin": true}`). The cursor's moves are sent to the server as
// `mdl/cursorMoved`, so that an unpinned window follows the material
// under the cursor (`mdl.preview.followCursor`).
import * as vscode from "vscode";
import { materialAt } from "./materialAt";
import type { Session } from "./session";

export async function previewMaterialAtCursor(session: Session, pin = false): Promise<void> {
  const editor = vscode.window.activeTextEditor;
  if (!editor || editor.document.languageId !== "mdl") {
    void vscode.window.showInformationMessage("Preview Material works on an MDL document: open one first.");
    return;
  }
  if (!session.languageClient) {
    await session.start();
  }
  if (!session.languageClient) {
    return;
  }
  const symbols =
    (await vscode.commands.executeCommand<vscode.DocumentSymbol[] | undefined>(
      "vscode.executeDocumentSymbolProvider",
      editor.document.uri,
    )) ?? [];
  const material = materialAt(symbols, editor.selection.active);
  session.log.info(
    `preview at ${editor.document.uri.toString()}:${editor.selection.active.line + 1}: ` +
      `${symbols.length} symbols, material ${material ?? "none"}`,
  );
  if (!material) {
    void vscode.window.showInformationMessage(
      "There is no material at the cursor: put the cursor inside a material definition.",
    );
    return;
  }
  const uri = editor.document.uri.toString();
  if (pin) {
    await vscode.commands.executeCommand("mdl.previewMaterial", uri, material, { pin: true });
  } else {
    await vscode.commands.executeCommand("mdl.previewMaterial", uri, material);
  }
}

/** How long the cursor rests before its place is sent: a selection drag
 * or held arrow key sends one notification, not one a character. */
const cursorRestMilliseconds = 150;

/** Sends the cursor's place in MDL documents to the server. */
export function followCursor(session: Session): vscode.Disposable {
  let timer: NodeJS.Timeout | undefined;
  const subscription = vscode.window.onDidChangeTextEditorSelection((event) => {
    if (event.textEditor.document.languageId !== "mdl") {
      return;
    }
    clearTimeout(timer);
    timer = setTimeout(() => {
      const client = session.languageClient;
      const position = event.textEditor.selection.active;
      void client
        ?.sendNotification("mdl/cursorMoved", {
          textDocument: { uri: event.textEditor.document.uri.toString() },
          position: { line: position.line, character: position.character },
        })
        .catch(() => undefined);
    }, cursorRestMilliseconds);
  });
  return new vscode.Disposable(() => {
    clearTimeout(timer);
    subscription.dispose();
  });
}
