// "MDL: Preview Material at Cursor": asks the server to open the material
// preview for the material around the cursor, through the server's
// `mdl.previewMaterial` command (the one the "Preview material" code lens
// runs, with the same arguments: the document's URI and the material).
import * as vscode from "vscode";
import { materialAt } from "./materialAt";
import type { Session } from "./session";

export async function previewMaterialAtCursor(session: Session): Promise<void> {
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
  await vscode.commands.executeCommand("mdl.previewMaterial", editor.document.uri.toString(), material);
}
