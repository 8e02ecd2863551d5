// "MDL: Show Syntax Tree": a read-only document beside the editor with the
// tree-sitter tree of the active MDL document, as the server parses it
// (the `mdl/syntaxTree` request, docs/server.md), kept current as it changes.
import * as vscode from "vscode";
import type { Session } from "./session";

export const syntaxTreeScheme = "mdl-syntax-tree";

interface SyntaxTreeAnswer {
  tree: string;
}

export class SyntaxTreeProvider implements vscode.TextDocumentContentProvider, vscode.Disposable {
  private readonly changes = new vscode.EventEmitter<vscode.Uri>();
  readonly onDidChange = this.changes.event;
  private readonly subscriptions: vscode.Disposable[] = [];
  private readonly pending = new Map<string, NodeJS.Timeout>();

  constructor(private readonly session: Session) {
    this.subscriptions.push(
      vscode.workspace.onDidChangeTextDocument((event) => {
        if (event.document.languageId !== "mdl") {
          return;
        }
        const tree = treeUri(event.document.uri);
        const shown = vscode.workspace.textDocuments.some((doc) => doc.uri.toString() === tree.toString());
        if (!shown) {
          return;
        }
        clearTimeout(this.pending.get(tree.toString()));
        this.pending.set(
          tree.toString(),
          setTimeout(() => this.changes.fire(tree), 150),
        );
      }),
    );
  }

  async provideTextDocumentContent(uri: vscode.Uri, token: vscode.CancellationToken): Promise<string> {
    const client = this.session.languageClient;
    if (!client) {
      return "// The MDL language server is not running.";
    }
    const source = vscode.Uri.parse(uri.query, true);
    const answer = await client.sendRequest<SyntaxTreeAnswer | null>(
      "mdl/syntaxTree",
      { textDocument: { uri: source.toString() } },
      token,
    );
    return answer?.tree ?? `// The server has no syntax tree of ${source.toString()}.`;
  }

  async show(): Promise<void> {
    const editor = vscode.window.activeTextEditor;
    if (!editor || editor.document.languageId !== "mdl") {
      void vscode.window.showInformationMessage("Show Syntax Tree works on an MDL document: open one first.");
      return;
    }
    const document = await vscode.workspace.openTextDocument(treeUri(editor.document.uri));
    await vscode.window.showTextDocument(document, {
      viewColumn: vscode.ViewColumn.Beside,
      preserveFocus: true,
      preview: false,
    });
  }

  dispose(): void {
    this.pending.forEach((timer) => clearTimeout(timer));
    this.subscriptions.forEach((subscription) => subscription.dispose());
    this.changes.dispose();
  }
}

function treeUri(source: vscode.Uri): vscode.Uri {
  const name = source.path.split("/").pop() ?? "module.mdl";
  return vscode.Uri.from({ scheme: syntaxTreeScheme, path: `/${name}.tree`, query: source.toString() });
}
