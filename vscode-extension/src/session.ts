// The language client's lifecycle: finding the server, starting and
// restarting it, its log, and the status bar item that shows its state.
import * as os from "node:os";
import * as path from "node:path";
import * as vscode from "vscode";
import {
  LanguageClient,
  type LanguageClientOptions,
  type ServerOptions,
  State,
  TransportKind,
} from "vscode-languageclient/node";
import { resolveServer } from "./serverPath";

const binaryName = process.platform === "win32" ? "mdl-lsp.exe" : "mdl-lsp";

export class Session implements vscode.Disposable {
  readonly log: vscode.LogOutputChannel;
  private readonly traceLog: vscode.LogOutputChannel;
  private readonly status: vscode.StatusBarItem;
  private client: LanguageClient | undefined;

  constructor(private readonly context: vscode.ExtensionContext) {
    this.log = vscode.window.createOutputChannel("MDL Language Server", { log: true });
    this.traceLog = vscode.window.createOutputChannel("MDL Language Server Trace", { log: true });
    this.status = vscode.window.createStatusBarItem("mdl.status", vscode.StatusBarAlignment.Left, 10);
    this.status.name = "MDL Language Server";
    this.status.command = "mdl.showLog";
    this.showState("stopped", "not started");
    this.status.show();
  }

  /** The running client, if there is one. */
  get languageClient(): LanguageClient | undefined {
    return this.client?.state === State.Running ? this.client : undefined;
  }

  async start(): Promise<void> {
    if (this.client) {
      return;
    }
    const settings = vscode.workspace.getConfiguration("mdl");
    const extraEnv = settings.get<Record<string, string> | null>("server.extraEnv") ?? {};
    const env = { ...process.env, ...extraEnv };
    const found = resolveServer({
      configured: settings.get<string | null>("server.path"),
      bundled: this.context.asAbsolutePath(path.join("server", binaryName)),
      pathVariable: env.PATH,
      binaryName,
      home: os.homedir(),
    });
    if (!found.ok) {
      this.showState("failed", found.message);
      this.log.error(found.message);
      const choice = await vscode.window.showErrorMessage(found.message, "Open Settings", "Show Log");
      if (choice === "Open Settings") {
        await vscode.commands.executeCommand("workbench.action.openSettings", "mdl.server.path");
      } else if (choice === "Show Log") {
        this.log.show();
      }
      return;
    }
    this.log.info(`starting ${found.path} (from ${found.source})`);
    // The client adds `--stdio` itself (TransportKind.stdio).
    const executable = { command: found.path, options: { env } };
    const serverOptions: ServerOptions = {
      run: { ...executable, transport: TransportKind.stdio },
      debug: { ...executable, transport: TransportKind.stdio },
    };
    const clientOptions: LanguageClientOptions = {
      documentSelector: [{ scheme: "file", language: "mdl" }],
      outputChannel: this.log,
      traceOutputChannel: this.traceLog,
      initializationOptions: { searchPaths: settings.get<string[]>("searchPaths") ?? [] },
      // The server pulls the `mdl` section; a change of it is sent as it is.
      synchronize: { configurationSection: "mdl" },
      markdown: { isTrusted: false, supportHtml: false },
    };
    const client = new LanguageClient("mdl", "MDL Language Server", serverOptions, clientOptions);
    this.client = client;
    client.onDidChangeState((change) => {
      if (client !== this.client) {
        return;
      }
      if (change.newState === State.Running) {
        const info = client.initializeResult?.serverInfo;
        this.showState("running", `${info?.name ?? "mdl-lsp"} ${info?.version ?? ""} at ${found.path}`);
      } else if (change.newState === State.Starting) {
        this.showState("starting", found.path);
      } else {
        this.showState("stopped", "the server stopped; click for its log");
      }
    });
    this.showState("starting", found.path);
    try {
      await client.start();
    } catch (error) {
      const message = `The MDL language server (${found.path}) did not start: ${String(error)}`;
      this.log.error(message);
      this.showState("failed", message);
      this.client = undefined;
      await client.dispose().catch(() => undefined);
      void vscode.window.showErrorMessage(message, "Show Log").then((choice) => {
        if (choice) {
          this.log.show();
        }
      });
    }
  }

  async stop(): Promise<void> {
    const client = this.client;
    this.client = undefined;
    if (client) {
      await client.dispose().catch((error) => this.log.warn(`stopping the server: ${String(error)}`));
    }
    this.showState("stopped", "stopped");
  }

  /** Stops the server and starts it again, finding its binary anew. */
  async restart(): Promise<void> {
    await this.stop();
    await this.start();
  }

  private showState(state: "starting" | "running" | "stopped" | "failed", detail: string): void {
    const icon = { starting: "$(loading~spin)", running: "$(check)", stopped: "$(circle-slash)", failed: "$(error)" }[state];
    this.status.text = `${icon} MDL`;
    this.status.tooltip = new vscode.MarkdownString(`**MDL language server**: ${state}\n\n${detail}\n\nClick to show the log.`);
    this.status.backgroundColor =
      state === "failed" ? new vscode.ThemeColor("statusBarItem.errorBackground") : undefined;
    this.status.accessibilityInformation = { label: `MDL language server: ${state}` };
  }

  dispose(): void {
    void this.stop();
    this.status.dispose();
    this.log.dispose();
    this.traceLog.dispose();
  }
}
