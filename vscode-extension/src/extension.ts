// The MDL extension: the language client of mdl-lsp and the commands
// around it. The language itself (grammar, configuration, snippets and
// semantic token scopes) is declared in package.json.
import * as vscode from "vscode";
import { followCursor, previewMaterialAtCursor } from "./preview";
import { Session } from "./session";
import { SyntaxTreeProvider, syntaxTreeScheme } from "./syntaxTree";

let session: Session | undefined;

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  const current = new Session(context);
  session = current;
  const syntaxTrees = new SyntaxTreeProvider(current);
  context.subscriptions.push(
    current,
    syntaxTrees,
    vscode.workspace.registerTextDocumentContentProvider(syntaxTreeScheme, syntaxTrees),
    vscode.commands.registerCommand("mdl.restartServer", () => current.restart()),
    vscode.commands.registerCommand("mdl.showLog", () => current.log.show()),
    vscode.commands.registerCommand("mdl.showSyntaxTree", () => syntaxTrees.show()),
    vscode.commands.registerCommand("mdl.previewMaterialAtCursor", () => previewMaterialAtCursor(current)),
    vscode.commands.registerCommand("mdl.pinPreviewMaterialAtCursor", () => previewMaterialAtCursor(current, true)),
    followCursor(current),
    vscode.workspace.onDidChangeConfiguration((event) => {
      // Search paths reach the running server as settings; the binary and
      // its environment need a new process.
      if (event.affectsConfiguration("mdl.server")) {
        void current.restart();
      }
    }),
    // Trusting the workspace makes its own mdl.server settings count.
    vscode.workspace.onDidGrantWorkspaceTrust(() => current.restart()),
  );
  await current.start();
}

export async function deactivate(): Promise<void> {
  await session?.stop();
  session = undefined;
}
